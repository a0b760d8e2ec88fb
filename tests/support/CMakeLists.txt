# loopscope_test_support: what tests and benchmarks share (synthetic seabed and correspondences,
# temporary folders, the real-scan locations, small datasets). Not part of the product.
# The build folder's paths, generated here so no test source depends on the folder (TestPaths.hpp).
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/TestPaths.cpp CONTENT
     "#include \"support/TestPaths.hpp\"\nnamespace loopscope::test {\nconst char* batchExe() { return \"$<TARGET_FILE:loopscope-batch>\"; }\nconst char* testOutputDir() { return \"${CMAKE_BINARY_DIR}/test-output\"; }\n}  // namespace loopscope::test\n")
add_library(loopscope_test_support STATIC SyntheticSeabed.cpp ${CMAKE_CURRENT_BINARY_DIR}/TestPaths.cpp)
target_include_directories(loopscope_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(loopscope_test_support PUBLIC loopscope_core PRIVATE loopscope_warnings)
