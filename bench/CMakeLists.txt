# Benchmarks: each prints its figures; the latest are in bench/RESULTS.md.
add_executable(harness_bench harness_bench.cpp)
target_link_libraries(harness_bench PRIVATE vkvr_harness vkvr_warnings)
add_executable(exact_bench exact_bench.cpp)
target_link_libraries(exact_bench PRIVATE vkvr_renderer vkvr_warnings)
add_executable(pt_bench pt_bench.cpp)
target_link_libraries(pt_bench PRIVATE vkvr_renderer vkvr_warnings)
target_compile_definitions(pt_bench PRIVATE VKVR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
