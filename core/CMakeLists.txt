# loopscope_core: the headless library. Public headers use Eigen and std only; PCL, OpenCV,
# Embree and TBB are PRIVATE.
file(GLOB_RECURSE LOOPSCOPE_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# The seed paper's numbers, compiled in so the study report needs no data files at run time.
set(LOOPSCOPE_PAPER_REFERENCE_FILE ${PROJECT_SOURCE_DIR}/resources/paper-reference.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${LOOPSCOPE_PAPER_REFERENCE_FILE})
file(READ ${LOOPSCOPE_PAPER_REFERENCE_FILE} LOOPSCOPE_PAPER_REFERENCE)
configure_file(src/study/PaperReferenceData.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/PaperReferenceData.cpp @ONLY)
add_library(loopscope_core STATIC ${LOOPSCOPE_CORE_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/PaperReferenceData.cpp)
add_library(loopscope::core ALIAS loopscope_core)
target_include_directories(loopscope_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(loopscope_core SYSTEM PRIVATE ${PCL_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(loopscope_core PRIVATE ${PCL_DEFINITIONS}
                           LOOPSCOPE_VERSION="${PROJECT_VERSION}")
target_link_libraries(loopscope_core
  PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE loopscope_warnings ${PCL_LIBRARIES} ${OpenCV_LIBS} TBB::tbb embree nanoflann::nanoflann
          nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX Ceres::ceres)
set_target_properties(loopscope_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
# GCC 12 reports a false -Warray-bounds inside Eigen's SSE loads when PCL's GICP instantiates
# Eigen::umeyama<float>; the code is third-party, so only that file drops the warning.
# The compatibility graph: -O3 vectorises the portable pair loop (the AVX2 one is written out),
# whose sqrt vectorises only without errno.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/alignment/teaser/CompatibilityGraph.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/src/alignment/teaser/CompatibilityGraphSimd.cpp
                            PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno")
# Debian's PCL is built as C++14, where Eigen gives PCL's classes their own operator new /
# delete; under C++17 Eigen leaves them out. The descriptor files instantiate PCL's SHOT frame
# estimator, which libpcl also creates and deletes inside SHOT's and USC's initCompute(); the
# loader may bind that delete to the deleting destructor emitted here, so here Eigen behaves as in
# PCL's build (ASan reported alloc-dealloc-mismatch otherwise). Only those operators change.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/features/pcl/DescribeHistograms.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/src/features/pcl/DescribeShapeContexts.cpp
                            PROPERTIES COMPILE_DEFINITIONS "EIGEN_HAS_CXX17_OVERALIGN=0")
# Our SHOT kernel repeats PCL's arithmetic bit for bit: no fused multiply-adds (a -march with FMA
# would otherwise contract a * b + c and round once where PCL rounds twice).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/features/pcl/ShotKernel.cpp
                            PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno;-ffp-contract=off")
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/alignment/pcl/GicpAligner.cpp
                            PROPERTIES COMPILE_OPTIONS "-Wno-array-bounds")
loopscope_sanitize(loopscope_core)  # sanitizer presets only (cmake/LoopscopeSanitize.cmake)
