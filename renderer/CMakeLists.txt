# vkvr_renderer: the renderer library (spec, meshes, camera, transfer function,
# optics, exact integrator, Vulkan projected tetrahedra, image I/O).
# Each concept folder adds its own sources with target_sources().
add_library(vkvr_renderer STATIC)
target_include_directories(vkvr_renderer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vkvr_renderer
  PUBLIC glm::glm nlohmann_json::nlohmann_json
  PRIVATE vkvr_warnings Threads::Threads ZLIB::ZLIB OpenEXR::OpenEXR PkgConfig::CERF
          opencv_core opencv_imgcodecs Vulkan::Vulkan vkvr_shaders)

foreach(dir util spec mesh image camera transfer optics exact vk render study)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# The version every image header records (render/render.cpp).
target_compile_definitions(vkvr_renderer PRIVATE VKVR_VERSION="${PROJECT_VERSION}")

add_subdirectory(cmd)
