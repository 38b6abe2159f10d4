# SPDX-License-Identifier: Apache-2.0
# Tests of sdh-loop-latency's pieces: the cyclictest output parser on captured real output, the
# command lines, /proc reading, child processes, the table, cyclictest run for a second, and the
# loop body. Included from tests/CMakeLists.txt, where catch_main is defined.
set(SDH_LOOP_LATENCY_TEST_DIR ${CMAKE_CURRENT_LIST_DIR})

add_executable(loop_latency_tests
  ${SDH_LOOP_LATENCY_TEST_DIR}/test_child_process.cpp
  ${SDH_LOOP_LATENCY_TEST_DIR}/test_cyclictest_histogram.cpp
  ${SDH_LOOP_LATENCY_TEST_DIR}/test_cyclictest_side.cpp
  ${SDH_LOOP_LATENCY_TEST_DIR}/test_latency_table.cpp
  ${SDH_LOOP_LATENCY_TEST_DIR}/test_loop_latency_options.cpp
  ${SDH_LOOP_LATENCY_TEST_DIR}/test_proc_scheduling.cpp
)
target_compile_definitions(loop_latency_tests PRIVATE
  SDH_CYCLICTEST_DATA_DIR="${SDH_LOOP_LATENCY_TEST_DIR}/data")
target_link_libraries(loop_latency_tests PRIVATE sdh_loop_latency catch_main)
catch_discover_tests(loop_latency_tests TEST_PREFIX "loop latency: ")

# Counts every heap allocation in the process, so it lives in its own binary, left out of
# sanitizer builds (the sanitizers replace malloc themselves).
if(NOT SDH_SANITIZE AND NOT SDH_TSAN)
  add_executable(loop_latency_allocation_tests ${SDH_LOOP_LATENCY_TEST_DIR}/test_grasp_turn_tick.cpp
    ${CMAKE_SOURCE_DIR}/tests/support/allocation_counter.cpp
    ${CMAKE_SOURCE_DIR}/tests/support/allocation_counter_check.cpp)
  target_link_libraries(loop_latency_allocation_tests PRIVATE sdh_loop_latency catch_main)
  catch_discover_tests(loop_latency_allocation_tests TEST_PREFIX "loop latency alloc: ")
endif()
