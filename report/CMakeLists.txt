# loopscope_report: headless plots (QCustomPlot) and HTML -> PDF (QTextDocument + QPdfWriter).
# Needs no display: it runs Qt on the offscreen platform when QT_QPA_PLATFORM is unset.
# Core stays Qt-free; the batch app (and the GUI, for a per-loop-closure report) link this.
file(GLOB LOOPSCOPE_REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(loopscope_report STATIC ${LOOPSCOPE_REPORT_SOURCES})
add_library(loopscope::report ALIAS loopscope_report)
target_include_directories(loopscope_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(loopscope_report
  PUBLIC loopscope_core Qt5::Gui
  PRIVATE loopscope_warnings Qt5::Widgets Qt5::PrintSupport QCustomPlot::QCustomPlot)
loopscope_sanitize(loopscope_report)  # sanitizer presets only
