# SPDX-License-Identifier: Apache-2.0
# sdh-loop-latency: the control loop's latency beside cyclictest's. Cheap to build (no Google
# Benchmark), so it is built always and its pieces are unit-tested; run it with scripts/latency.
add_library(sdh_loop_latency STATIC
  ${CMAKE_CURRENT_LIST_DIR}/child_process.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cyclictest_histogram.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cyclictest_side.cpp
  ${CMAKE_CURRENT_LIST_DIR}/grasp_turn_tick.cpp
  ${CMAKE_CURRENT_LIST_DIR}/latency_table.cpp
  ${CMAKE_CURRENT_LIST_DIR}/loop_latency_options.cpp
  ${CMAKE_CURRENT_LIST_DIR}/proc_scheduling.cpp
)
target_include_directories(sdh_loop_latency PUBLIC ${CMAKE_CURRENT_LIST_DIR})
target_link_libraries(sdh_loop_latency PUBLIC sdh_rt sdh_core sdh_test_support)

add_executable(sdh-loop-latency ${CMAKE_CURRENT_LIST_DIR}/loop_latency.cpp)
target_link_libraries(sdh-loop-latency PRIVATE sdh_loop_latency)
