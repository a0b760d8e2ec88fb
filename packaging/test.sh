#!/usr/bin/env bash
# The README's second command: install what is missing, build, run the whole test suite under
# a virtual X display (Mesa llvmpipe; Debian's VTK has no OSMesa).
set -euo pipefail
cd "$(dirname "$0")/.."
bash packaging/install-deps.sh
start=$(date +%s)
bash packaging/build.sh ci
echo "test: build took $(( $(date +%s) - start )) s"
export LIBGL_ALWAYS_SOFTWARE=1 QT_QPA_PLATFORM="${QT_QPA_PLATFORM:-xcb}"
xvfb-run -a -s "-screen 0 1280x1024x24" ctest --preset ci "$@"
echo "test: suite done at $(( $(date +%s) - start )) s"
# ASan + UBSan, TSan and short fuzz runs (docs/reliability.md, "Sanitizers");
# LOOPSCOPE_SANITIZE_STAGES="" skips them.
bash packaging/sanitize.sh
echo "test: everything done at $(( $(date +%s) - start )) s"
