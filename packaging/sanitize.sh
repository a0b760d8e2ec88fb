#!/usr/bin/env bash
# The sanitizer and fuzzing stages of the test command (packaging/test.sh runs this after the ci
# build and suite; docs/reliability.md, "Sanitizers" says what each covers and what it costs):
#   asan  ASan + UBSan build of loopscope's code (cmake/LoopscopeSanitize.cmake); the core tests
#         (they include the CLI tests, which run the instrumented loopscope-batch), the cli.* tests
#         and the fuzz-corpus replays
#   tsan  oneTBB 2021.8 built from Debian's own source package with TSan (Debian's libtbb is not
#         instrumented: TSan would see none of its synchronisation and report every task), then
#         loopscope's code with TSan; the multi-threaded tests (TSAN_TESTS below)
#   fuzz  the libFuzzer targets (clang 14, ASan + UBSan) for LOOPSCOPE_FUZZ_SECONDS each (30),
#         starting from their corpora (copied: nothing is written into tests/fuzz)
# LOOPSCOPE_SANITIZE_STAGES picks stages ("asan tsan fuzz" by default; "" runs none).
set -euo pipefail
cd "$(dirname "$0")/.."
stages="${LOOPSCOPE_SANITIZE_STAGES-asan tsan fuzz}"
jobs="${LOOPSCOPE_BUILD_JOBS:-2}"
fuzz_seconds="${LOOPSCOPE_FUZZ_SECONDS:-30}"
# Multi-threaded tests: TBB tasks (descriptors, matching, the compatibility graph, the study's jobs,
# the simulator and the dataset builder), cancellation and progress from other threads, file locks.
TSAN_TESTS="Descriptor.*:DescriptorMatcher.*:CompatibilityGraph.*:MaxClique.*:CoarseAligner.*:FeatureCache.*"
TSAN_TESTS+=":PipelineSession.*:StudyTest.*:Study.*:ShardedStudy.*:Simulator.*:SubmapBuilder.*:FileLock.*"
TSAN_TESTS+=":RunHeartbeat.*:HugeClouds.*:FeatureMatching.*"

summary=()
timed() {  # timed NAME COMMAND...: runs it, records its wall time
  local name="$1" start=$SECONDS
  shift
  echo "sanitize: $name"
  "$@"
  summary+=("$name $((SECONDS - start)) s")
}

build_asan() {
  cmake --preset asan -Wno-dev >build-asan-configure.log 2>&1 || { tail -30 build-asan-configure.log >&2; exit 1; }
  rm -f build-asan-configure.log
  local replays
  replays=$(sed -n 's/^set(LOOPSCOPE_FUZZ_TARGETS \(.*\))$/\1/p' tests/fuzz/CMakeLists.txt | sed 's/\([a-z_]*\)/\1_replay/g')
  # shellcheck disable=SC2086
  cmake --build --preset asan -j "$jobs" --target loopscope-batch loopscope_core_tests $replays
}
test_asan() {
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
  export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp:print_suppressions=0"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$PWD/tests/sanitizers/ubsan.supp"
  ctest --test-dir build/asan -j "$jobs" --output-on-failure --no-tests=error -L '^core$'
  ctest --test-dir build/asan -j "$jobs" --output-on-failure --no-tests=error -R '^(cli|fuzz)\.'
}

tbb_tsan() {  # oneTBB from Debian's source package (the version Debian ships), built with TSan
  local dir=build/tbb-tsan base=http://deb.debian.org/debian/pool/main/o/onetbb
  [ -f "$dir/install/lib/cmake/TBB/TBBConfig.cmake" ] && return 0
  mkdir -p "$dir"
  curl -fsSL -o "$dir/orig.tar.xz" "$base/onetbb_2021.8.0.orig.tar.xz"
  curl -fsSL -o "$dir/debian.tar.xz" "$base/onetbb_2021.8.0-2+deb12u1.debian.tar.xz"
  sha256sum -c - <<EOF
7e9111b8bb59c8800bf6d0b06afe7b0891937443d2dae1ee1101c8e2ede6a7ef  $dir/orig.tar.xz
EOF
  rm -rf "$dir/src" && mkdir -p "$dir/src"
  tar -xf "$dir/orig.tar.xz" -C "$dir/src" --strip-components=1
  tar -xf "$dir/debian.tar.xz" -C "$dir/src"
  while read -r p; do
    [ -n "$p" ] && patch -s -d "$dir/src" -p1 <"$dir/src/debian/patches/$p"
  done <"$dir/src/debian/patches/series"
  cmake -S "$dir/src" -B "$dir/build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTBB_SANITIZE=thread \
    -DTBB_TEST=OFF -DTBB_EXAMPLES=OFF -DTBB_STRICT=OFF -DTBBMALLOC_BUILD=OFF -DTBB_DISABLE_HWLOC_AUTOMATIC_SEARCH=ON \
    -DCMAKE_INSTALL_PREFIX="$PWD/$dir/install" >"$dir/configure.log" 2>&1 || { tail -20 "$dir/configure.log" >&2; exit 1; }
  cmake --build "$dir/build" -j "$jobs" --target install >"$dir/build.log" 2>&1 || { tail -20 "$dir/build.log" >&2; exit 1; }
}
build_tsan() {
  cmake --preset tsan -Wno-dev >build-tsan-configure.log 2>&1 || { tail -30 build-tsan-configure.log >&2; exit 1; }
  rm -f build-tsan-configure.log
  cmake --build --preset tsan -j "$jobs" --target loopscope-batch loopscope_core_tests
}
test_tsan() {
  # libgomp is not instrumented either: OpenMP loops (PCL's normals, ICP) run on one thread here.
  export OMP_NUM_THREADS=1
  export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/tests/sanitizers/tsan.supp"
  export LD_LIBRARY_PATH="$PWD/build/tbb-tsan/install/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
  (cd build/tsan/tests && ./loopscope_core_tests --gtest_filter="$TSAN_TESTS" --gtest_brief=1)
}

build_fuzz() {
  cmake --preset fuzz -Wno-dev >build-fuzz-configure.log 2>&1 || { tail -30 build-fuzz-configure.log >&2; exit 1; }
  rm -f build-fuzz-configure.log
  cmake --build --preset fuzz -j "$jobs"
}
run_fuzz() {
  export ASAN_OPTIONS="detect_leaks=0:abort_on_error=1" UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  local root=$PWD work target
  work=$(mktemp -d)
  for target in $(sed -n 's/^set(LOOPSCOPE_FUZZ_TARGETS \(.*\))$/\1/p' tests/fuzz/CMakeLists.txt); do
    local args=()
    case "$target" in
      fuzz_cloud) args+=("-dict=$root/tests/fuzz/dict/cloud.dict") ;;
      fuzz_manifest | fuzz_settings | fuzz_raw) args+=("-dict=$root/tests/fuzz/dict/json.dict") ;;
    esac
    mkdir -p "$work/$target"
    cp -r "tests/fuzz/corpus/$target/." "$work/$target/"
    (cd "$work" && "$root/build/fuzz/tests/fuzz/$target" -max_total_time="$fuzz_seconds" -timeout=20 \
      -rss_limit_mb=3072 -print_final_stats=1 "${args[@]}" "$target" 2>"$target.log") || {
      tail -40 "$work/$target.log" >&2
      echo "sanitize: $target found a crash; its input is in $work (add it to tests/fuzz/corpus/$target)" >&2
      exit 1
    }
    echo "  $target: $(grep -E '^stat::number_of_executed_units' "$work/$target.log" | awk '{print $2}') executions" \
      "in ${fuzz_seconds} s, $(grep -oE 'cov: [0-9]+' "$work/$target.log" | tail -1)"
  done
  rm -rf "$work"
}

for stage in $stages; do
  case "$stage" in
    asan) timed "asan build" build_asan && timed "asan tests" test_asan ;;
    tsan) timed "tsan oneTBB" tbb_tsan && timed "tsan build" build_tsan && timed "tsan tests" test_tsan ;;
    fuzz) timed "fuzz build" build_fuzz && timed "fuzz runs (${fuzz_seconds} s a target)" run_fuzz ;;
    *) echo "sanitize: unknown stage '$stage' (asan, tsan, fuzz)" >&2; exit 2 ;;
  esac
done
for line in "${summary[@]}"; do echo "sanitize: $line"; done
