# Fuzz targets for every parser of outside input (docs/reliability.md).
#
# Ordinary builds: each target is linked with replay_main.cpp and replays its corpus
# (tests/fuzz/corpus/TARGET: seed files and every input that once crashed) as a test.
# The `fuzz` preset (clang + libFuzzer, ASan + UBSan): each target is a libFuzzer binary,
#   cmake --preset fuzz && cmake --build --preset fuzz
#   build/fuzz/tests/fuzz/fuzz_cloud -max_total_time=1800 -dict=tests/fuzz/dict/cloud.dict \
#     CORPUS tests/fuzz/corpus/fuzz_cloud
set(LOOPSCOPE_FUZZ_TARGETS fuzz_cloud fuzz_manifest fuzz_settings fuzz_raw fuzz_correspondences fuzz_results)
foreach(target ${LOOPSCOPE_FUZZ_TARGETS})
  if(LOOPSCOPE_FUZZ)
    add_executable(${target} ${target}.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    set(replay ${target}_replay)
    add_executable(${replay} ${target}.cpp replay_main.cpp)
    target_link_libraries(${replay} PRIVATE loopscope_core loopscope_warnings)
    add_test(NAME fuzz.${target}_corpus COMMAND ${replay} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
    set_tests_properties(fuzz.${target}_corpus PROPERTIES LABELS "fuzz" TIMEOUT 300
                         PASS_REGULAR_EXPRESSION "replayed [1-9][0-9]* inputs")
    set(target ${replay})
  endif()
  target_link_libraries(${target} PRIVATE loopscope_core loopscope_warnings)
endforeach()
