#!/usr/bin/env bash
# Installs every Debian 12 package loopscope needs to build, test and package.
# Idempotent and non-interactive; prints nothing when everything is present.
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build ccache pkg-config git dpkg-dev file clang-format python3
  # core libraries
  libeigen3-dev libpcl-dev libflann-dev libqhull-dev libnanoflann-dev
  libopencv-dev
  libtbb-dev libembree-dev nlohmann-json3-dev libcli11-dev
  # pose-graph optimisation (loopscope-batch optimise)
  libceres-dev
  # GUI and rendering
  qtbase5-dev libqt5opengl5-dev libvtk9-dev libvtk9-qt-dev libqcustomplot-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # the sanitizer stages (packaging/sanitize.sh): what fetches and builds Debian's oneTBB source
  # with TSan. (Its optional libfuzzer stage also needs clang-14 libfuzzer-14-dev libomp-14-dev.)
  curl xz-utils patch
  # offscreen display for rendering tests, and tools the tests use to look at output
  xvfb xauth libgl1-mesa-dri libglx-mesa0 imagemagick poppler-utils
  # the package check: man page, desktop entry and AppStream metainfo validators
  man-db desktop-file-utils appstream
  # the study on a real local Slurm cluster (tests/slurm/run-slurm-test.sh, docs/cluster.md)
  slurm-wlm munge
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages: ${missing[*]}" >&2
  echo "install-deps: run this script as root (or with sudo) to install them" >&2
  exit 1
fi

echo "install-deps: installing ${#missing[@]} missing package(s): ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
# One update per run; apt-get install with an old list fails on a fresh machine.
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/tmp/loopscope-apt.log 2>&1 || {
  echo "install-deps: apt-get install failed; last lines of /tmp/loopscope-apt.log:" >&2
  tail -20 /tmp/loopscope-apt.log >&2
  exit 1
}
echo "install-deps: done"
