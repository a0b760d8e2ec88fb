#!/usr/bin/env bash
# usage: run.sh NAME PRESET [simulate --set args...]   -> $DIAG_DIR/NAME-{raw,ds,sub,study}, NAME.txt (run from the project root; DIAG_DIR defaults to ./diag)
mkdir -p "${DIAG_DIR:-diag}"
set -euo pipefail
B=${LOOPSCOPE_BATCH:-build/ci/app/loopscope-batch}
name=$1; preset=$2; shift 2
sets=(); for s in "$@"; do sets+=(--set "$s"); done
d=${DIAG_DIR:-diag}
if [ ! -f $d/$name-ds/manifest.json ]; then
  /usr/bin/time -f "simulate %e s %M KB" $B simulate --preset $preset --seed 1 ${sets[@]+"${sets[@]}"} --out $d/$name-raw > $d/$name.sim.log 2>&1
  /usr/bin/time -f "build %e s %M KB" $B build --raw $d/$name-raw --out $d/$name-ds --jobs 2 > $d/$name.build.log 2>&1
  du -sh $d/$name-raw/laser >> $d/$name.build.log 2>/dev/null || true
  rm -rf $d/$name-raw/laser   # keep the disk; the dataset is what the study reads
fi
python3 docs/diagnosis/subset.py $d/$name-ds $d/$name-sub > $d/$name.subset.txt
/usr/bin/time -f "study %e s" $B study $d/$name-sub --out $d/$name-study --config ${CONFIG:-docs/diagnosis/panel.json} --jobs 2 > $d/$name.study.log 2>&1 || true
python3 docs/diagnosis/tables.py "$name::$d/$name-study/features.csv" > $d/$name.txt
cat $d/$name.txt
