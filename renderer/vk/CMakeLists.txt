# The Vulkan renderers: the shared part here (context, device selection,
# buffers, the framebuffer the host writes and reads), projected tetrahedra in
# pt/, the ray marcher in raymarch/.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/pt/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/raymarch/*.cpp)
target_sources(vkvr_renderer PRIVATE ${sources})
