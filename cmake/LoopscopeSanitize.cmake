# Sanitizer builds: the asan (ASan + UBSan) and tsan presets, run by packaging/sanitize.sh as
# part of the test command (docs/reliability.md, "Sanitizers").
#
# Instrumented: the translation units each sanitizer is there for (below). Everything else —
# PCL's detector and descriptor templates, registration, Ceres, the test sources — compiles with
# exactly the ci preset's command, so ccache serves it from the ci build: a sanitizer build
# recompiles what it checks, not the project (GCC with ASan + UBSan compiles 2-4 times slower,
# and the test command must stay well inside its CI budget). Every executable links the runtime.
set(LOOPSCOPE_SANITIZE "" CACHE STRING "Sanitizers for loopscope's code: address,undefined (asan preset) or thread")
set_property(CACHE LOOPSCOPE_SANITIZE PROPERTY STRINGS "" "address,undefined" "thread")

# ASan + UBSan: the code that reads outside input and manages files and buffers by hand (cloud,
# manifest, raw survey, config and results readers and writers, the correspondence CSV and the
# coarse solver, the report).
set(LOOPSCOPE_SANITIZE_ONLY_address
    "/(core/src/(io|dataset|raw|study|report|base|cloud|submaps)/|core/src/alignment/(CorrespondenceCsv|teaser/)|report/src/)")
# TSan: the code that runs on several threads (TBB tasks, the study's jobs, cancellation and
# progress callbacks from workers). Every source that starts TBB work must be here: TBB's
# hand-over is inline template code, and TSan reports false races when it cannot see it
# (tests/tools/check-tsan-coverage.py, the hygiene.tsan_coverage test, holds the list to that).
set(LOOPSCOPE_SANITIZE_ONLY_thread
    "/core/src/(features/pcl/(Describe|ShotKernel|FpfhKernel)|features/(DescriptorMatcher|FeatureCache)|alignment/teaser/|study/|base/|sim/|submaps/|pipeline/|cloud/|metrics/)")

if(LOOPSCOPE_SANITIZE)
  if(LOOPSCOPE_SANITIZE STREQUAL "thread")
    set(LOOPSCOPE_SANITIZE_FLAGS -fsanitize=thread)
    set(LOOPSCOPE_SANITIZE_ONLY "${LOOPSCOPE_SANITIZE_ONLY_thread}")
  elseif(LOOPSCOPE_SANITIZE STREQUAL "address,undefined")
    # UBSan without its null, alignment and vptr checks: those instrument every member access
    # and made GCC 4.4x slower on our sources (2.1x without them). A null dereference still
    # stops the run (SIGSEGV, reported by ASan with its stack); x86 loads do not fault misaligned.
    # EIGEN_MALLOC_ALREADY_ALIGNED=1: under ASan Eigen switches to its own aligned allocator, so an
    # object allocated in an instrumented file and freed by an inline function of an
    # uninstrumented one was freed at the wrong address (a bad-free). ASan's malloc aligns to 16
    # bytes as glibc's does, which is all Eigen asks for here.
    set(LOOPSCOPE_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize=vptr,alignment,null,nonnull-attribute,returns-nonnull-attribute
        -fno-sanitize-recover=undefined -DEIGEN_MALLOC_ALREADY_ALIGNED=1)
    set(LOOPSCOPE_SANITIZE_ONLY "${LOOPSCOPE_SANITIZE_ONLY_address}")
  else()
    message(FATAL_ERROR "LOOPSCOPE_SANITIZE: '${LOOPSCOPE_SANITIZE}' is not address,undefined or thread")
  endif()
  # -O1 (the sanitizers' advice; GCC compiles it 30 % faster than -O2 with them), -g1: file and
  # line in reports. -Wno-error: GCC's warnings change under instrumentation (-Wstringop-overflow,
  # -Wmaybe-uninitialized false alarms); the ci build holds the code to -Werror.
  list(APPEND LOOPSCOPE_SANITIZE_FLAGS -O1 -fno-omit-frame-pointer -g1 -Wno-error)
  add_link_options(-fsanitize=${LOOPSCOPE_SANITIZE})
  message(STATUS "sanitizers: ${LOOPSCOPE_SANITIZE} on sources matching ${LOOPSCOPE_SANITIZE_ONLY}")
endif()

# Instruments the matching .cpp sources of `target` (call it in the folder that defines the target).
function(loopscope_sanitize target)
  if(NOT LOOPSCOPE_SANITIZE)
    return()
  endif()
  get_target_property(sources ${target} SOURCES)
  get_target_property(dir ${target} SOURCE_DIR)
  foreach(src ${sources})
    if(NOT IS_ABSOLUTE "${src}")
      set(src "${dir}/${src}")
    endif()
    if(src MATCHES "\\.cpp$" AND src MATCHES "${LOOPSCOPE_SANITIZE_ONLY}")
      set_property(SOURCE ${src} APPEND PROPERTY COMPILE_OPTIONS ${LOOPSCOPE_SANITIZE_FLAGS})
    endif()
  endforeach()
endfunction()
