find_package(benchmark REQUIRED)
add_executable(core_bench core_bench.cpp)
target_link_libraries(core_bench PRIVATE sdh_core sdh_test_support benchmark::benchmark)
