target_sources(vkvr_renderer PRIVATE camera.cpp)
