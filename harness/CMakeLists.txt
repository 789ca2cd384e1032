# vkvr_harness: the paper's difference classification (Section 4) on OpenCV.
add_library(vkvr_harness STATIC)
target_include_directories(vkvr_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vkvr_harness
  PUBLIC vkvr_renderer opencv_core opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json
  PRIVATE vkvr_warnings Threads::Threads)
file(GLOB VKVR_HARNESS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
target_sources(vkvr_harness PRIVATE ${VKVR_HARNESS_SOURCES})

file(GLOB VKVR_HARNESS_CMD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd/*.cpp)
if(VKVR_HARNESS_CMD_SOURCES)
  add_executable(harness ${VKVR_HARNESS_CMD_SOURCES})
  target_link_libraries(harness PRIVATE vkvr_harness vkvr_warnings CLI11::CLI11)
endif()
target_compile_definitions(vkvr_harness PRIVATE VKVR_VERSION="${PROJECT_VERSION}")
