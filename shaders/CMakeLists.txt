# GLSL -> SPIR-V at build time with glslang, embedded in the binary as
# uint32_t arrays (generated header shaders/spirv.h: one array per shader,
# named after the file, e.g. tet_classify.comp -> vkvr::spirv::ktet_classify_comp).
set(VKVR_SHADERS "" CACHE INTERNAL "")
file(GLOB VKVR_SHADER_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*.comp ${CMAKE_CURRENT_SOURCE_DIR}/*.vert
     ${CMAKE_CURRENT_SOURCE_DIR}/*.frag ${CMAKE_CURRENT_SOURCE_DIR}/*.geom)
file(GLOB VKVR_SHADER_INCLUDES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.glsl)

set(gen ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(spv_files "")
foreach(src ${VKVR_SHADER_SOURCES})
  get_filename_component(name ${src} NAME)
  set(spv ${gen}/${name}.spv)
  add_custom_command(OUTPUT ${spv}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}
    COMMAND ${GLSLANG_VALIDATOR} --target-env vulkan1.2 -I${CMAKE_CURRENT_SOURCE_DIR} -o ${spv} ${src}
    DEPENDS ${src} ${VKVR_SHADER_INCLUDES}
    COMMENT "glslang ${name}" VERBATIM)
  list(APPEND spv_files ${spv})
endforeach()

add_custom_command(OUTPUT ${gen}/spirv.h ${gen}/spirv.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT_DIR=${gen} "-DSPV_FILES=${spv_files}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_spirv.cmake
  DEPENDS ${spv_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_spirv.cmake
  COMMENT "embedding SPIR-V" VERBATIM)

add_library(vkvr_shaders STATIC ${gen}/spirv.cpp)
target_include_directories(vkvr_shaders PUBLIC ${gen})
