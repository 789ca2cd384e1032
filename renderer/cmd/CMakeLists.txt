# The vkvr command line: main plus one file per subcommand. Commands only
# parse arguments, call the library and print.
file(GLOB VKVR_CMD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_cmd.cpp)
add_executable(vkvr vkvr.cpp ${VKVR_CMD_SOURCES})
target_link_libraries(vkvr PRIVATE vkvr_renderer vkvr_harness vkvr_warnings CLI11::CLI11)
target_compile_definitions(vkvr PRIVATE VKVR_VERSION="${PROJECT_VERSION}")
