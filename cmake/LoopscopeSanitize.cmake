# Sanitizer builds: the asan (ASan + UBSan) and tsan presets, run by packaging/sanitize.sh as
# part of the test command (docs/reliability.md, "Sanitizers").
#
# loopscope's own translation units are instrumented; a few that only drive third-party
# templates (PCL's detectors and registration, Ceres) are left as the ci preset compiles them:
# their bytes are PCL's, and ccache then serves them from the ci build, so a sanitizer build
# recompiles what it checks, not the whole project. Test sources are not instrumented (what
# they call is) and compile as in ci for the same reason. Every executable links the runtime.
set(LOOPSCOPE_SANITIZE "" CACHE STRING "Sanitizers for loopscope's code: address,undefined (asan preset) or thread")
set_property(CACHE LOOPSCOPE_SANITIZE PROPERTY STRINGS "" "address,undefined" "thread")

if(LOOPSCOPE_SANITIZE)
  if(NOT LOOPSCOPE_SANITIZE MATCHES "^(address,undefined|address|undefined|thread)$")
    message(FATAL_ERROR "LOOPSCOPE_SANITIZE: '${LOOPSCOPE_SANITIZE}' is not address,undefined or thread")
  endif()
  # -Wno-error: GCC's warnings change under instrumentation (-Wstringop-overflow, -Wmaybe-uninitialized
  # false alarms); the ci build holds the code to -Werror.
  set(LOOPSCOPE_SANITIZE_FLAGS -fsanitize=${LOOPSCOPE_SANITIZE} -fno-omit-frame-pointer -g -Wno-error)
  if(LOOPSCOPE_SANITIZE MATCHES "undefined")
    list(APPEND LOOPSCOPE_SANITIZE_FLAGS -fno-sanitize-recover=undefined)
  endif()
  add_link_options(-fsanitize=${LOOPSCOPE_SANITIZE})
  message(STATUS "sanitizers: ${LOOPSCOPE_SANITIZE}")
endif()

# Left uninstrumented: PCL's detectors and registration wrappers and the Ceres optimiser (a
# single call into the library each); under TSan the descriptors stay instrumented, for their
# parallel chunks (features/pcl/ParallelFeature.hpp).
set(LOOPSCOPE_SANITIZE_SKIP_COMMON "alignment/pcl/|graph/PoseGraphOptimiser|alignment/FineCovariance|features/pcl/Detect")
set(LOOPSCOPE_SANITIZE_SKIP_thread "${LOOPSCOPE_SANITIZE_SKIP_COMMON}")
set(LOOPSCOPE_SANITIZE_SKIP_other "${LOOPSCOPE_SANITIZE_SKIP_COMMON}|features/pcl/Describe")

# Instruments the .cpp sources of `target` (call it in the folder that defines the target).
function(loopscope_sanitize target)
  if(NOT LOOPSCOPE_SANITIZE)
    return()
  endif()
  if(LOOPSCOPE_SANITIZE STREQUAL "thread")
    set(skip "${LOOPSCOPE_SANITIZE_SKIP_thread}")
  else()
    set(skip "${LOOPSCOPE_SANITIZE_SKIP_other}")
  endif()
  get_target_property(sources ${target} SOURCES)
  foreach(src ${sources})
    if(NOT src MATCHES "\\.cpp$" OR src MATCHES "${skip}")
      continue()
    endif()
    set_property(SOURCE ${src} APPEND PROPERTY COMPILE_OPTIONS ${LOOPSCOPE_SANITIZE_FLAGS})
  endforeach()
endfunction()
