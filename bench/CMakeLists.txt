find_package(benchmark REQUIRED)
add_executable(csgen_bench bench_certify.cpp bench_transitions.cpp)
target_link_libraries(csgen_bench PRIVATE csgen_motion benchmark::benchmark benchmark::benchmark_main ${CSGEN_JEMALLOC})
