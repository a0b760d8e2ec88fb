#!/usr/bin/env bash
# The README's first command: install what is missing, build (Release), run the main job on
# the built-in default data: simulate the demo survey, build its dataset of coloured submaps,
# run the evaluation study on it and write its report.
set -euo pipefail
cd "$(dirname "$0")/.."
bash packaging/install-deps.sh
bash packaging/build.sh release
bin=build/release/app
out="${LOOPSCOPE_DEMO_DIR:-out/demo}"
mkdir -p "$out"
# Each step is skipped when its output is complete (simulate and build are deterministic), so
# rerunning after an interruption picks up where it stopped.
if [ ! -f "$out/raw/survey.json" ]; then
  rm -rf "$out/raw" "$out/dataset" "$out/results"
  "$bin/loopscope-batch" simulate --preset demo --seed 1 --out "$out/raw" --pictures "$out/pictures"
fi
if [ ! -f "$out/dataset/manifest.json" ]; then
  rm -rf "$out/dataset" "$out/results"
  "$bin/loopscope-batch" build --raw "$out/raw" --out "$out/dataset"
fi
"$bin/loopscope-batch" info "$out/dataset"
# The study: 48 detector x descriptor pairs on every loop closure, the ISS + USC pipeline, and
# keypoint repeatability on four submaps (resources/demo-study.json). Resumable: rerun this
# script after an interruption and it continues where it stopped.
"$bin/loopscope-batch" study "$out/dataset" --out "$out/results" --config resources/demo-study.json || [ $? -eq 3 ]
"$bin/loopscope-batch" report "$out/results"
results=$(cd "$out/results" && pwd)  # absolute, whether LOOPSCOPE_DEMO_DIR is relative or not
echo "demo: report at $results/report.html and $results/report.pdf"
real="${LOOPSCOPE_REAL_DATA:-../shared/data/real}"
if [ -d "$real" ]; then
  shopt -s nullglob
  files=("$real"/*/*.pcd "$real"/*/*.ply)
  "$bin/loopscope-batch" info "${files[@]}"
fi
echo "demo: raw survey in $out/raw, dataset in $out/dataset, scene pictures in $out/pictures"
if [ -n "${DISPLAY:-}" ] && [ -z "${CI:-}" ]; then
  echo "demo: opening the GUI on the demo dataset $out/dataset"
  "$bin/loopscope" "$out/dataset" || true
fi
