# optics_glsl_test runs shaders/optics_probe.comp itself, so it needs the
# embedded SPIR-V (vkvr_renderer links it privately).
target_link_libraries(optics_glsl_test PRIVATE vkvr_shaders)
