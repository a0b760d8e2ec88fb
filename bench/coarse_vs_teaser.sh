#!/usr/bin/env bash
# Side-by-side coarse alignment: loopscope's solver vs TEASER++ on the same correspondence
# files, in one run (issue 17).
#
#   bash bench/coarse_vs_teaser.sh TEASER_PREFIX [BUILD_DIR] [WORK_DIR]
#
# TEASER_PREFIX: where TEASER++ was installed (include/teaser/registration.h,
# lib/libteaser_registration.so); build it from its public source outside this project (see
# docs/alignment.md, "Against TEASER++"). Without it the script says so and exits 0.
# BUILD_DIR: a loopscope build (default build/release, else build/ci). Prints a Markdown
# table: median ms over REPEAT warm runs (env, default 21; x20 at 100 correspondences and x2 at
# 1000, where one solve is microseconds and one run's noise is most of it), both single-threaded and with
# THREADS (default 2), the clique and inlier counts, the rotation / translation error against
# the generated truth, and the ratio TEASER++ / ours.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(dirname "$here")"
prefix="${1:-}"
if [[ -z "$prefix" || ! -f "$prefix/include/teaser/registration.h" ]]; then
  echo "coarse_vs_teaser: skipped: no TEASER++ install given (expected PREFIX/include/teaser/registration.h)"
  exit 0
fi
build="${2:-}"
if [[ -z "$build" ]]; then
  for b in "$root/build/release" "$root/build/ci"; do [[ -x "$b/app/loopscope-batch" ]] && build="$b" && break; done
fi
batch="$build/app/loopscope-batch"
[[ -x "$batch" ]] || { echo "coarse_vs_teaser: no loopscope-batch in '$build'; build first" >&2; exit 1; }
work="${3:-$(mktemp -d /tmp/coarse-vs-teaser.XXXXXX)}"
mkdir -p "$work"
repeat="${REPEAT:-21}"
threads="${THREADS:-2}"
noise_bound=0.05
libdir="$prefix/lib"
[[ -d "$prefix/lib64" && ! -d "$libdir" ]] && libdir="$prefix/lib64"
peer="$work/teaser_peer"
g++ -O3 -DNDEBUG -std=c++17 -fopenmp "$here/peer/teaser_peer.cpp" -o "$peer" -I"$prefix/include" \
  $(pkg-config --cflags eigen3) -L"$libdir" -Wl,-rpath,"$libdir" -lteaser_registration
cases=("100 0.5" "100 0.9" "100 0.95" "1000 0.1" "1000 0.5" "1000 0.9" "1000 0.95" "5000 0.5" "5000 0.9"
       "5000 0.95")
echo "loopscope $("$batch" --version | head -1); TEASER++ from $prefix; noise 0.01 m, bound $noise_bound m," \
     "5 m cube, median of warm runs ($((repeat * 20)) at 100, $((repeat * 2)) at 1000, $repeat at 5000); files in $work"
echo
echo "| correspondences / outliers | threads | TEASER++ ms | loopscope ms | ratio | TEASER++ clique / inliers / rot deg / trans m | loopscope clique / final / rot deg / trans m |"
echo "|---|---|---|---|---|---|---|"
for c in "${cases[@]}"; do
  read -r n frac <<<"$c"
  name="$work/n${n}_o${frac}"
  python3 "$here/make_correspondences.py" "$n" "$frac" "$name" --seed "$n"
  runs=$repeat
  ((n <= 100)) && runs=$((repeat * 20))
  ((n > 100 && n <= 1000)) && runs=$((repeat * 2))
  for t in 1 "$threads"; do
    OMP_NUM_THREADS="$t" "$peer" "$name.csv" "$noise_bound" "$runs" "$t" >"$name.teaser.$t.json"
    "$batch" coarse "$name.csv" --noise-bound "$noise_bound" --max-correspondences 0 --min-inliers 3 \
      --repeat "$runs" --threads "$t" --json >"$name.ours.$t.json" || true
    python3 - "$name" "$t" "$n" "$frac" <<'PY'
import json, math, sys
name, t, n, frac = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4])
truth = json.load(open(name + ".truth.json"))
T0 = truth["T_target_source"]
def err(T):
    R = [[sum(T[i][k] * T0[j][k] for k in range(3)) for j in range(3)] for i in range(3)]
    c = max(-1.0, min(1.0, (R[0][0] + R[1][1] + R[2][2] - 1) / 2))
    dt = math.sqrt(sum((T[i][3] - T0[i][3]) ** 2 for i in range(3)))
    return math.degrees(math.acos(c)), dt
p = json.load(open(f"{name}.teaser.{t}.json"))
o = json.load(open(f"{name}.ours.{t}.json"))
pr, pt = err(p["T_target_source"])
orr, ot = err(o["T_target_source"])
exact = set(o["final_inliers"]) == set(truth["inliers"])
print(f"| {n} / {frac*100:.0f} % | {t} | {p['median_ms']:.3f} | {o['median_ms']:.3f} | "
      f"{p['median_ms'] / max(o['median_ms'], 1e-9):.1f}x | {p['clique']} / {p['translation_inliers']} / {pr:.4f} / {pt:.4f} | "
      f"{o['clique']} / {len(o['final_inliers'])}{'' if exact else ' (not the true set)'} / {orr:.4f} / {ot:.4f} |")
PY
  done
done
