#!/usr/bin/env bash
# The sanitizer stages of the test command (packaging/test.sh runs this after the ci build and
# suite; docs/reliability.md, "Sanitizers", says what each covers, what it leaves out and what it
# costs):
#   asan      ASan + UBSan on the code that reads outside input (cmake/LoopscopeSanitize.cmake);
#             the core tests (they include the CLI tests, which run loopscope-batch built with
#             it), the cli.* tests, the fuzz-corpus replays, then every fuzz target on mutated
#             corpus inputs for LOOPSCOPE_FUZZ_SECONDS (20) each (tests/fuzz/replay_main.cpp)
#   tsan      oneTBB 2021.8 built from Debian's own source package with TSan (Debian's libtbb is
#             not instrumented: TSan would see none of its synchronisation and flag every task),
#             then loopscope's multi-threaded code with TSan; the multi-threaded tests (TSAN_TESTS)
#   libfuzzer the coverage-guided libFuzzer targets (clang 14; a full clang build of core, so not
#             in the default stages): LOOPSCOPE_FUZZ_SECONDS each from the corpora
# LOOPSCOPE_SANITIZE_STAGES picks stages ("asan tsan" by default; "" runs none).
set -euo pipefail
cd "$(dirname "$0")/.."
stages="${LOOPSCOPE_SANITIZE_STAGES-asan tsan}"
jobs="${LOOPSCOPE_BUILD_JOBS:-2}"
fuzz_seconds="${LOOPSCOPE_FUZZ_SECONDS:-20}"
# Multi-threaded tests: TBB tasks (descriptors, matching, the compatibility graph, the study's jobs,
# the simulator and the dataset builder), cancellation and progress from other threads, file locks.
TSAN_TESTS="Descriptor.*:DescriptorMatcher.*:CompatibilityGraph.*:MaxClique.*:CoarseAligner.*:FeatureCache.*"
TSAN_TESTS+=":PipelineSession.*:StudyTest.*:Study.*:ShardedStudy.*:Simulator.*:SubmapBuilder.*:FileLock.*"
TSAN_TESTS+=":RunHeartbeat.*:FeatureMatching.*"
# ... less the ones that spend their tens of seconds simulating and building surveys single-threaded.
TSAN_TESTS+="-FileLock.ABuildForce*:Simulator.SameSeed*:Simulator.ALaserWindow*:SubmapBuilder.TrueNavigation*"

# No display here (test.sh runs the suite under Xvfb, these stages after it): Qt in the report
# command draws offscreen, as it does when QT_QPA_PLATFORM is unset.
export QT_QPA_PLATFORM=offscreen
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
  replays=$(fuzz_targets | sed 's/\([a-z_]*\)/\1_replay/g')
  # shellcheck disable=SC2086
  cmake --build --preset asan -j "$jobs" --target loopscope-batch loopscope_core_tests $replays
}
asan_env() {
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
  export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp:print_suppressions=0"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$PWD/tests/sanitizers/ubsan.supp"
}
test_asan() {
  asan_env
  # Left to the ci suite: the kill-at-random-points tests (timing, not memory: each spawns the CLI
  # a dozen times) and tests that spend their time in code this build does not instrument
  # (PCL's detectors and descriptors, ICP, the simulator).
  ctest --test-dir build/asan -j "$jobs" --output-on-failure --no-tests=error -L '^core$' \
    -E '(Killed|KillLoses|^Simulator\.|^Descriptor\.|^KeypointDetector\.|^Repeatability\.|^FineAligner\.|^FeatureMatching\.|^HugeClouds\.Sigterm)'
  ctest --test-dir build/asan -j "$jobs" --output-on-failure --no-tests=error -R '^(cli|fuzz)\.'
}
mutate_asan() {  # every fuzz target on mutated corpus inputs, two at a time
  asan_env
  local root=$PWD target pids=() logs=()
  for target in $(fuzz_targets); do
    local args=(--mutate-seconds "$fuzz_seconds" --seed 21 --last-input "build/asan/$target.last-input")
    case "$target" in
      fuzz_cloud) args+=(--dict tests/fuzz/dict/cloud.dict) ;;
      fuzz_manifest | fuzz_settings | fuzz_raw) args+=(--dict tests/fuzz/dict/json.dict) ;;
    esac
    "build/asan/tests/fuzz/${target}_replay" "tests/fuzz/corpus/$target" "${args[@]}" >"build/asan/$target.log" 2>&1 &
    pids+=($!)
    logs+=("$target")
    if [ ${#pids[@]} -ge "$jobs" ]; then wait_mutants; fi
  done
  wait_mutants
}
wait_mutants() {
  local i
  for i in "${!pids[@]}"; do
    if ! wait "${pids[$i]}"; then
      tail -40 "build/asan/${logs[$i]}.log" >&2
      echo "sanitize: ${logs[$i]} failed on a mutated input: build/asan/${logs[$i]}.last-input" \
        "(add it to tests/fuzz/corpus/${logs[$i]} once fixed)" >&2
      exit 1
    fi
    echo "  ${logs[$i]}: $(grep -E '^ran ' "build/asan/${logs[$i]}.log")"
  done
  pids=()
  logs=()
}
fuzz_targets() { sed -n 's/^set(LOOPSCOPE_FUZZ_TARGETS \(.*\))$/\1/p' tests/fuzz/CMakeLists.txt; }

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
tsan_env() {
  # libgomp is not instrumented either: OpenMP loops run on one thread here (base/OmpThreads.hpp).
  export OMP_NUM_THREADS=1
  # history_size=4 keeps more of each thread's past accesses, so the earlier side of a report keeps its
  # stack (and a suppression can match it); the default lost it once in CI.
  export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:history_size=4:suppressions=$PWD/tests/sanitizers/tsan.supp"
  # Built against Debian's libtbb (the same 2021.8 headers, so the ci build's objects are reused);
  # run against the instrumented one, which has the same soname.
  export LD_LIBRARY_PATH="$PWD/build/tbb-tsan/install/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
}
build_tsan() {
  tsan_env  # the build lists the tests by running the test binary
  cmake --preset tsan -Wno-dev >build-tsan-configure.log 2>&1 || { tail -30 build-tsan-configure.log >&2; exit 1; }
  rm -f build-tsan-configure.log
  cmake --build --preset tsan -j "$jobs" --target loopscope-batch loopscope_core_tests
}
test_tsan() {
  tsan_env
  # ldd's whole output first, then the check: `ldd | grep -q` under pipefail fails whenever grep
  # exits on its match before ldd has written its last line (SIGPIPE), as it did once in CI.
  local libs
  libs=$(ldd build/tsan/tests/loopscope_core_tests 2>&1) || true
  case "$libs" in
    *"build/tbb-tsan/install/lib/libtbb.so.12"*) ;;
    *)
      echo "$libs" | grep -iE 'tbb|not found|not a dynamic' >&2 || echo "$libs" | tail -5 >&2
      echo "sanitize: the tsan tests would not load the instrumented libtbb (above: what ldd resolved)" >&2
      exit 1
      ;;
  esac
  # Address-space randomisation off for the TSan run: GCC 12's TSan runtime is reported to abort
  # with "unexpected memory mapping" on kernels that randomise more mmap bits (not seen here,
  # where vm.mmap_rnd_bits is 28; the run passes either way).
  local norandom=()
  if setarch "$(uname -m)" -R true 2>/dev/null; then norandom=(setarch "$(uname -m)" -R); fi
  (cd build/tsan/tests && "${norandom[@]}" ./loopscope_core_tests --gtest_filter="$TSAN_TESTS" --gtest_brief=1)
}

build_fuzz() {
  command -v clang++-14 >/dev/null || { echo "sanitize: the libfuzzer stage needs: apt-get install clang-14" \
    "libfuzzer-14-dev libomp-14-dev" >&2; exit 1; }
  cmake --preset fuzz -Wno-dev >build-fuzz-configure.log 2>&1 || { tail -30 build-fuzz-configure.log >&2; exit 1; }
  rm -f build-fuzz-configure.log
  cmake --build --preset fuzz -j "$jobs"
}
run_fuzz() {
  export ASAN_OPTIONS="detect_leaks=0:abort_on_error=1" UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  local root=$PWD work target
  work=$(mktemp -d)
  for target in $(fuzz_targets); do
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
    asan)
      timed "asan build" build_asan
      timed "asan tests" test_asan
      timed "asan mutated inputs (${fuzz_seconds} s a target)" mutate_asan
      ;;
    tsan) timed "tsan oneTBB" tbb_tsan && timed "tsan build" build_tsan && timed "tsan tests" test_tsan ;;
    libfuzzer) timed "libfuzzer build" build_fuzz && timed "libfuzzer runs (${fuzz_seconds} s a target)" run_fuzz ;;
    *) echo "sanitize: unknown stage '$stage' (asan, tsan, libfuzzer)" >&2; exit 2 ;;
  esac
done
for line in "${summary[@]}"; do echo "sanitize: $line"; done
