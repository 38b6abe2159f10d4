# SPDX-License-Identifier: Apache-2.0
find_package(benchmark REQUIRED)
add_executable(core_bench core_bench.cpp)
target_link_libraries(core_bench PRIVATE sdh_core sdh_test_support benchmark::benchmark)

add_executable(sim_bench sim_bench.cpp)
target_include_directories(sim_bench PRIVATE ${CMAKE_SOURCE_DIR}/vcan-sim/tests/physics)
target_compile_definitions(sim_bench PRIVATE SDH_SIM_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/vcan-sim/scenarios")
target_link_libraries(sim_bench PRIVATE sdh_sim benchmark::benchmark)
