file(GLOB LOOPSCOPE_BATCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/batch/*.cpp)
add_executable(loopscope-batch ${LOOPSCOPE_BATCH_SOURCES})
target_include_directories(loopscope-batch PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/batch)
target_link_libraries(loopscope-batch PRIVATE loopscope_core loopscope_report loopscope_warnings CLI11::CLI11
                      nlohmann_json::nlohmann_json)
install(TARGETS loopscope-batch RUNTIME DESTINATION bin)
loopscope_sanitize(loopscope-batch)

if(LOOPSCOPE_BUILD_GUI)
  add_executable(loopscope gui/main.cpp gui/ScriptedRun.cpp)
  target_link_libraries(loopscope PRIVATE loopscope_widgets loopscope_core loopscope_warnings)
  vtk_module_autoinit(TARGETS loopscope MODULES ${VTK_LIBRARIES})
  install(TARGETS loopscope RUNTIME DESTINATION bin)
endif()
