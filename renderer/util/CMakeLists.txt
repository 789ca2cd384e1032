target_sources(vkvr_renderer PRIVATE error.cpp atomic_file.cpp parallel.cpp)
