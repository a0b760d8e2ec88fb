find_package(GTest REQUIRED)
include(GoogleTest)

set(LOOPSCOPE_TEST_OUTPUT_DIR ${CMAKE_BINARY_DIR}/test-output)
file(MAKE_DIRECTORY ${LOOPSCOPE_TEST_OUTPUT_DIR})

function(loopscope_test_defaults target)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE
    LOOPSCOPE_REAL_DATA_DIR="${LOOPSCOPE_REAL_DATA_DIR}"
    LOOPSCOPE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    # Calls, not strings: the same in every build folder (support/TestPaths.hpp).
    LOOPSCOPE_TEST_OUTPUT_DIR=loopscope::test::testOutputDir\(\)
    LOOPSCOPE_BATCH_EXE=loopscope::test::batchExe\(\))
  target_compile_options(${target} PRIVATE -include ${CMAKE_CURRENT_SOURCE_DIR}/support/TestPaths.hpp)
  target_link_libraries(${target} PRIVATE loopscope_test_support loopscope_warnings GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
endfunction()

file(GLOB_RECURSE CORE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
add_executable(loopscope_core_tests ${CORE_TEST_SOURCES})
loopscope_test_defaults(loopscope_core_tests)
target_link_libraries(loopscope_core_tests PRIVATE loopscope_core)
# A few private pieces of core are tested directly (NanoKdTree against PCL's FLANN tree).
target_include_directories(loopscope_core_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
target_include_directories(loopscope_core_tests SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(loopscope_core_tests PRIVATE ${PCL_LIBRARIES})
add_dependencies(loopscope_core_tests loopscope-batch)
gtest_discover_tests(loopscope_core_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "core" TIMEOUT 600)

if(LOOPSCOPE_BUILD_GUI)
  # Scene building and offscreen rendering: linked without Qt, so the scene code provably needs
  # no QApplication.
  file(GLOB SCENE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scene/*.cpp)
  add_executable(loopscope_scene_tests ${SCENE_TEST_SOURCES})
  loopscope_test_defaults(loopscope_scene_tests)
  target_link_libraries(loopscope_scene_tests PRIVATE loopscope_scene)
  vtk_module_autoinit(TARGETS loopscope_scene_tests MODULES ${LOOPSCOPE_SCENE_VTK})
  gtest_discover_tests(loopscope_scene_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS widgets)
endif()

if(LOOPSCOPE_BUILD_GUI)
  file(GLOB WIDGET_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/widgets/*.cpp)
  add_executable(loopscope_widgets_tests ${WIDGET_TEST_SOURCES})
  loopscope_test_defaults(loopscope_widgets_tests)
  target_link_libraries(loopscope_widgets_tests PRIVATE loopscope_widgets Qt5::Test)
  vtk_module_autoinit(TARGETS loopscope_widgets_tests MODULES ${VTK_LIBRARIES})
  target_compile_definitions(loopscope_widgets_tests PRIVATE LOOPSCOPE_DEMO_DATASET="${LOOPSCOPE_TEST_OUTPUT_DIR}/demo-dataset"
                             LOOPSCOPE_GUI_EXE="$<TARGET_FILE:loopscope>")
  # One label: PROPERTIES takes name/value pairs, so a ";" list would eat the TIMEOUT after it.
  gtest_discover_tests(loopscope_widgets_tests DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST TEST_FILTER "-GuiDemo.*"
                       PROPERTIES TIMEOUT 600 LABELS widgets)
  # Two discoveries of one executable: at test time (PRE_TEST), since two post-build runs of it
  # raced its own link ("Text file busy").
  # The GUI on the demo survey needs the dataset the fixture simulates and builds.
  gtest_discover_tests(loopscope_widgets_tests DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST TEST_FILTER "GuiDemo.*"
                       PROPERTIES FIXTURES_REQUIRED demo_dataset TIMEOUT 600 LABELS widgets)
endif()

# The command line, as a user runs it.
add_test(NAME cli.version COMMAND loopscope-batch --version)
set_tests_properties(cli.version PROPERTIES LABELS "cli" PASS_REGULAR_EXPRESSION "loopscope-batch ${PROJECT_VERSION}")
add_test(NAME cli.info_corrupt_file COMMAND loopscope-batch info ${CMAKE_CURRENT_SOURCE_DIR}/data/corrupt.pcd)
set_tests_properties(cli.info_corrupt_file PROPERTIES LABELS "cli" WILL_FAIL TRUE)
add_test(NAME cli.info_corrupt_file_message COMMAND ${CMAKE_COMMAND}
         -DEXE=$<TARGET_FILE:loopscope-batch> -DARGS=info\;${CMAKE_CURRENT_SOURCE_DIR}/data/corrupt.pcd
         -DEXPECT_RC=1 -DEXPECT_STDERR=corrupt.pcd:\ corrupt -P ${CMAKE_CURRENT_SOURCE_DIR}/RunExpect.cmake)
set_tests_properties(cli.info_corrupt_file_message PROPERTIES LABELS "cli")
add_test(NAME cli.unknown_subcommand COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:loopscope-batch>
         -DARGS=frobnicate -DEXPECT_RC=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/RunExpect.cmake)
set_tests_properties(cli.unknown_subcommand PROPERTIES LABELS "cli")
if(EXISTS ${LOOPSCOPE_REAL_DATA_DIR}/README.md)
  add_test(NAME cli.info_real_scan COMMAND loopscope-batch info
           ${LOOPSCOPE_REAL_DATA_DIR}/open3d_rgb_pair/cloud_bin_0.pcd)
  set_tests_properties(cli.info_real_scan PROPERTIES LABELS "cli"
                       PASS_REGULAR_EXPRESSION "3903 valid.*resolution.*fields +xyz rgb normals")
endif()

# simulate: bad input gives one clear message and a non-zero exit.
add_test(NAME cli.simulate_unknown_preset COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:loopscope-batch>
         -DARGS=simulate\;--preset\;atlantis\;--out\;${LOOPSCOPE_TEST_OUTPUT_DIR}/never -DEXPECT_RC=1
         -DEXPECT_STDERR=valid:\ demo -P ${CMAKE_CURRENT_SOURCE_DIR}/RunExpect.cmake)
add_test(NAME cli.simulate_refuses_non_empty_out COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:loopscope-batch>
         -DARGS=simulate\;--preset\;tiny\;--out\;${CMAKE_CURRENT_SOURCE_DIR}/data -DEXPECT_RC=1
         -DEXPECT_STDERR=--force -P ${CMAKE_CURRENT_SOURCE_DIR}/RunExpect.cmake)
set_tests_properties(cli.simulate_unknown_preset cli.simulate_refuses_non_empty_out PROPERTIES LABELS "cli")

# Report tests: plots and PDF with no display (Qt's offscreen platform; the library would
# choose it itself when QT_QPA_PLATFORM is unset, the environment makes it explicit).
file(GLOB REPORT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/report/*.cpp)
add_executable(loopscope_report_tests ${REPORT_TEST_SOURCES})
loopscope_test_defaults(loopscope_report_tests)
target_link_libraries(loopscope_report_tests PRIVATE loopscope_report loopscope_core Qt5::Gui)
gtest_discover_tests(loopscope_report_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS "core;report" TIMEOUT 300 ENVIRONMENT "QT_QPA_PLATFORM=offscreen")

# Dataset tests: run on the demo survey, simulated and built once by a fixture.
add_test(NAME fixture.demo_dataset COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:loopscope-batch>
         -DOUT=${LOOPSCOPE_TEST_OUTPUT_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/MakeDemoDataset.cmake)
set_tests_properties(fixture.demo_dataset PROPERTIES FIXTURES_SETUP demo_dataset LABELS "dataset" TIMEOUT 900)
file(GLOB DATASET_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dataset/*.cpp)
add_executable(loopscope_dataset_tests ${DATASET_TEST_SOURCES})
loopscope_test_defaults(loopscope_dataset_tests)
target_compile_definitions(loopscope_dataset_tests PRIVATE
  LOOPSCOPE_DEMO_RAW="${LOOPSCOPE_TEST_OUTPUT_DIR}/demo-raw"
  LOOPSCOPE_DEMO_DATASET="${LOOPSCOPE_TEST_OUTPUT_DIR}/demo-dataset")
target_link_libraries(loopscope_dataset_tests PRIVATE loopscope_core)
gtest_discover_tests(loopscope_dataset_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS "dataset" TIMEOUT 600 FIXTURES_REQUIRED demo_dataset)

# study: bad input gives one clear message and a non-zero exit.
add_test(NAME cli.study_bad_shard COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:loopscope-batch>
         -DARGS=study\;${CMAKE_CURRENT_SOURCE_DIR}/data\;--out\;${LOOPSCOPE_TEST_OUTPUT_DIR}/never\;--shard\;3/2
         -DEXPECT_RC=2 -DEXPECT_STDERR=K/N -P ${CMAKE_CURRENT_SOURCE_DIR}/RunExpect.cmake)
add_test(NAME cli.study_not_a_dataset COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:loopscope-batch>
         -DARGS=study\;${CMAKE_CURRENT_SOURCE_DIR}/data\;--out\;${LOOPSCOPE_TEST_OUTPUT_DIR}/never
         -DEXPECT_RC=1 -P ${CMAKE_CURRENT_SOURCE_DIR}/RunExpect.cmake)
add_test(NAME cli.report_not_results COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:loopscope-batch>
         -DARGS=report\;${CMAKE_CURRENT_SOURCE_DIR}/data -DEXPECT_RC=1 -DEXPECT_STDERR=loopscope-batch\ study
         -P ${CMAKE_CURRENT_SOURCE_DIR}/RunExpect.cmake)
add_test(NAME cli.status_not_results COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:loopscope-batch>
         -DARGS=status\;${CMAKE_CURRENT_SOURCE_DIR}/data -DEXPECT_RC=1 -DEXPECT_STDERR=not\ a\ study\ results\ folder
         -P ${CMAKE_CURRENT_SOURCE_DIR}/RunExpect.cmake)
add_test(NAME cli.merge_needs_out COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:loopscope-batch>
         -DARGS=merge\;${CMAKE_CURRENT_SOURCE_DIR}/data -DEXPECT_RC=2 -DEXPECT_STDERR=--out\ MERGED\ is\ required
         -P ${CMAKE_CURRENT_SOURCE_DIR}/RunExpect.cmake)
add_test(NAME cli.study_slurm_excludes_jobs COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:loopscope-batch>
         -DARGS=study\;${CMAKE_CURRENT_SOURCE_DIR}/data\;--out\;${LOOPSCOPE_TEST_OUTPUT_DIR}/never\;--slurm\;3\;--jobs\;2
         -DEXPECT_RC=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/RunExpect.cmake)
set_tests_properties(cli.study_bad_shard cli.study_not_a_dataset cli.report_not_results cli.status_not_results
                     cli.merge_needs_out cli.study_slurm_excludes_jobs PROPERTIES LABELS "cli")

# The package: cmake --install, CPack .deb with dpkg-shlibdeps dependencies, unpacked into a
# temporary root where the installed loopscope-batch --version must run.
find_program(LOOPSCOPE_DPKG_DEB dpkg-deb)
if(LOOPSCOPE_DPKG_DEB)
  add_test(NAME package.deb_installs_and_runs
           COMMAND bash ${CMAKE_SOURCE_DIR}/packaging/check-package.sh ${CMAKE_BINARY_DIR} ${PROJECT_VERSION})
  set_tests_properties(package.deb_installs_and_runs PROPERTIES LABELS "package" TIMEOUT 300
                       PASS_REGULAR_EXPRESSION "check-package: ok")
endif()

# Test helper for the kill test: the real main window driven by key presses.
if(LOOPSCOPE_BUILD_GUI)
  add_executable(loopscope_categorise_driver helpers/CategoriseDriver.cpp)
  target_link_libraries(loopscope_categorise_driver PRIVATE loopscope_widgets loopscope_warnings Qt5::Test)
  vtk_module_autoinit(TARGETS loopscope_categorise_driver MODULES ${VTK_LIBRARIES})
  add_dependencies(loopscope_widgets_tests loopscope_categorise_driver)
  target_compile_definitions(loopscope_widgets_tests PRIVATE
    LOOPSCOPE_CATEGORISE_DRIVER="$<TARGET_FILE:loopscope_categorise_driver>")
endif()

# Fuzz targets: in this build they replay their corpora (tests/fuzz/CMakeLists.txt).
add_subdirectory(fuzz)

# House format: every tracked C++ file is what clang-format makes of it (.clang-format).
add_test(NAME hygiene.clang_format COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/check-format.sh)
set_tests_properties(hygiene.clang_format PROPERTIES LABELS "hygiene" TIMEOUT 120
                     PASS_REGULAR_EXPRESSION "check-format: [0-9]+ files formatted")
# Architecture: no include runs against the layers of docs/architecture.md.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME hygiene.layering COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check-layering.py)
  set_tests_properties(hygiene.layering PROPERTIES LABELS "hygiene" TIMEOUT 60
                       PASS_REGULAR_EXPRESSION "no include against the layers")
  # TSan sees TBB's hand-over only where it is compiled: every threaded core source is instrumented.
  add_test(NAME hygiene.tsan_coverage COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check-tsan-coverage.py)
  set_tests_properties(hygiene.tsan_coverage PROPERTIES LABELS "hygiene" TIMEOUT 60
                       PASS_REGULAR_EXPRESSION "all instrumented by the tsan preset")
endif()

# The study on a real local Slurm (tests/slurm/run-slurm-test.sh, docs/cluster.md): munged,
# slurmctld and slurmd from Debian's slurm-wlm on localhost, a 3-shard job array of the demo
# dataset with a small config, scancel + resubmit, a failing shard. Skipped (exit 77, with the
# reason) when the daemons cannot start.
add_executable(loopscope_compare_study_tables helpers/CompareStudyTables.cpp)
target_include_directories(loopscope_compare_study_tables PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(loopscope_compare_study_tables PRIVATE loopscope_test_support loopscope_core loopscope_warnings
                      GTest::gtest)
add_test(NAME slurm.study_job_array
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/run-slurm-test.sh $<TARGET_FILE:loopscope-batch>
                 $<TARGET_FILE:loopscope_compare_study_tables> ${LOOPSCOPE_TEST_OUTPUT_DIR}/demo-dataset
                 ${LOOPSCOPE_TEST_OUTPUT_DIR}/slurm)
set_tests_properties(slurm.study_job_array PROPERTIES LABELS "slurm" TIMEOUT 900 SKIP_RETURN_CODE 77
                     FIXTURES_REQUIRED demo_dataset RUN_SERIAL TRUE)
