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
# glslang SOURCE into generated/NAME.spv with the preprocessor definitions that follow.
function(vkvr_spirv name src)
  set(spv ${gen}/${name}.spv)
  list(TRANSFORM ARGN PREPEND -D OUTPUT_VARIABLE defines)
  add_custom_command(OUTPUT ${spv}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}
    COMMAND ${GLSLANG_VALIDATOR} --target-env vulkan1.2 -I${CMAKE_CURRENT_SOURCE_DIR} ${defines} -o ${spv} ${src}
    DEPENDS ${src} ${VKVR_SHADER_INCLUDES}
    COMMENT "glslang ${name}" VERBATIM)
  set(spv_files ${spv_files} ${spv} PARENT_SCOPE)
endfunction()
foreach(src ${VKVR_SHADER_SOURCES})
  get_filename_component(name ${src} NAME)
  vkvr_spirv(${name} ${src})
endforeach()
# Variants of one source, each holding only the code of the pipelines that
# use it: lavapipe's compile time grows with all the code a shader reaches,
# before its specialization constants prune the branches they rule out
# (docs/pt.md, "Start-up").
vkvr_spirv(pt_simple.frag ${CMAKE_CURRENT_SOURCE_DIR}/pt.frag VKVR_SIMPLE_TETS)
vkvr_spirv(tet_project_gouraud.comp ${CMAKE_CURRENT_SOURCE_DIR}/tet_project.comp VKVR_GOURAUD)
# Lit specs: the shading code in its own variants, so that unlit frames run
# the very shaders they ran before lighting existed.
vkvr_spirv(pt_shaded.vert ${CMAKE_CURRENT_SOURCE_DIR}/pt.vert VKVR_SHADED)
vkvr_spirv(pt_shaded.frag ${CMAKE_CURRENT_SOURCE_DIR}/pt.frag VKVR_SHADED)
vkvr_spirv(pt_simple_shaded.frag ${CMAKE_CURRENT_SOURCE_DIR}/pt.frag VKVR_SIMPLE_TETS VKVR_SHADED)
# Specs with objects (pt_objects.glsl): the same again with VKVR_OBJECTS.
vkvr_spirv(pt_objects.vert ${CMAKE_CURRENT_SOURCE_DIR}/pt.vert VKVR_OBJECTS)
vkvr_spirv(pt_objects_shaded.vert ${CMAKE_CURRENT_SOURCE_DIR}/pt.vert VKVR_OBJECTS VKVR_SHADED)
vkvr_spirv(pt_objects.frag ${CMAKE_CURRENT_SOURCE_DIR}/pt.frag VKVR_OBJECTS)
vkvr_spirv(pt_objects_shaded.frag ${CMAKE_CURRENT_SOURCE_DIR}/pt.frag VKVR_OBJECTS VKVR_SHADED)
vkvr_spirv(pt_simple_objects.frag ${CMAKE_CURRENT_SOURCE_DIR}/pt.frag VKVR_SIMPLE_TETS VKVR_OBJECTS)
vkvr_spirv(pt_simple_objects_shaded.frag ${CMAKE_CURRENT_SOURCE_DIR}/pt.frag VKVR_SIMPLE_TETS VKVR_OBJECTS VKVR_SHADED)
vkvr_spirv(raymarch_shaded.comp ${CMAKE_CURRENT_SOURCE_DIR}/raymarch.comp VKVR_SHADED)
vkvr_spirv(raymarch_objects.comp ${CMAKE_CURRENT_SOURCE_DIR}/raymarch.comp VKVR_OBJECTS)
vkvr_spirv(raymarch_objects_shaded.comp ${CMAKE_CURRENT_SOURCE_DIR}/raymarch.comp VKVR_OBJECTS VKVR_SHADED)

add_custom_command(OUTPUT ${gen}/spirv.h ${gen}/spirv.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT_DIR=${gen} "-DSPV_FILES=${spv_files}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_spirv.cmake
  DEPENDS ${spv_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_spirv.cmake
  COMMENT "embedding SPIR-V" VERBATIM)

add_library(vkvr_shaders STATIC ${gen}/spirv.cpp)
target_include_directories(vkvr_shaders PUBLIC ${gen})
