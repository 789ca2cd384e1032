# vkvr_harness: the paper's difference classification (Section 4) on OpenCV.
add_library(vkvr_harness STATIC)
target_include_directories(vkvr_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vkvr_harness
  PUBLIC vkvr_renderer opencv_core opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json
  PRIVATE vkvr_warnings Threads::Threads ZLIB::ZLIB)
file(GLOB VKVR_HARNESS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
target_sources(vkvr_harness PRIVATE ${VKVR_HARNESS_SOURCES})

# The interactive report's script and style, embedded in the library as
# string literals (report_assets.h); editing either reconfigures.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/report_viewer.js ${CMAKE_CURRENT_SOURCE_DIR}/report_viewer.css)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/report_viewer.js VKVR_VIEWER_SCRIPT)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/report_viewer.css VKVR_VIEWER_STYLE)
configure_file(report_assets.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/report_assets.h @ONLY)
target_include_directories(vkvr_harness PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

file(GLOB VKVR_HARNESS_CMD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd/*.cpp)
if(VKVR_HARNESS_CMD_SOURCES)
  add_executable(harness ${VKVR_HARNESS_CMD_SOURCES})
  target_link_libraries(harness PRIVATE vkvr_harness vkvr_warnings CLI11::CLI11)
endif()
target_compile_definitions(vkvr_harness PRIVATE VKVR_VERSION="${PROJECT_VERSION}")
