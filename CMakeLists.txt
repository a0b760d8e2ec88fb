cmake_minimum_required(VERSION 3.22)
# C is needed: Debian's VTK 9.1 config asks for MPI's C component.
project(loopscope VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Loop-closure inspection and evaluation for subsea point-cloud submaps")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LOOPSCOPE_BUILD_GUI "Build the Qt/VTK GUI and widgets" ON)
option(LOOPSCOPE_BUILD_TESTS "Build the test suites" ON)
option(LOOPSCOPE_BUILD_BENCH "Build the benchmarks" ON)
option(LOOPSCOPE_WERROR "Treat warnings as errors" OFF)
option(LOOPSCOPE_FUZZ "Build the fuzz targets for libFuzzer (clang; the fuzz preset)" OFF)
set(LOOPSCOPE_REAL_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data/real"
    CACHE PATH "Folder of third-party real scans used by tests (skipped when absent)")

list(APPEND CMAKE_MODULE_PATH "${CMAKE_SOURCE_DIR}/cmake")
include(LoopscopeWarnings)
include(LoopscopeCcache)
include(LoopscopeSanitize)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PCL 1.13 REQUIRED COMPONENTS common io kdtree search filters features keypoints
             registration sample_consensus surface)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(TBB REQUIRED)
find_package(embree 3 REQUIRED)
find_package(nanoflann 1.4 REQUIRED)  # libnanoflann-dev: the exact kd-tree behind every neighbour search
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Ceres 2.1 REQUIRED)  # libceres-dev: pose-graph optimisation (core/src/graph only)
find_package(Threads REQUIRED)
find_package(Qt5 5.15 REQUIRED COMPONENTS Core Gui Widgets PrintSupport Test)
find_package(QCustomPlot REQUIRED)

# Our parallelism is explicit (TBB tasks, a few OpenMP loops with their own thread count).
# Eigen's own OpenMP GEMM inside those tasks forked a team per product (the brute-force
# descriptor distances) and spent a fifth of the study's CPU time in futex waits.
add_compile_definitions(EIGEN_DONT_PARALLELIZE)

add_subdirectory(core)
add_subdirectory(report)
if(LOOPSCOPE_BUILD_GUI)
  find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel RenderingCore
               RenderingOpenGL2 RenderingAnnotation RenderingFreeType InteractionStyle
               GUISupportQt IOImage ImagingCore)
  # The VTK modules of the Qt-free scene library (loopscope_scene): all of the above but GUISupportQt.
  set(LOOPSCOPE_SCENE_VTK VTK::CommonCore VTK::CommonDataModel VTK::RenderingCore VTK::RenderingOpenGL2
      VTK::RenderingAnnotation VTK::RenderingFreeType VTK::InteractionStyle VTK::IOImage VTK::ImagingCore)
  add_subdirectory(widgets)
endif()
add_subdirectory(app)

if(LOOPSCOPE_BUILD_TESTS OR LOOPSCOPE_BUILD_BENCH)
  add_subdirectory(tests/support)
endif()
if(LOOPSCOPE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LOOPSCOPE_BUILD_BENCH)
  add_subdirectory(bench)
endif()

include(packaging/Packaging.cmake)
