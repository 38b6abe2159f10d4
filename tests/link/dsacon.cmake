# SPDX-License-Identifier: Apache-2.0
# Tests of the DSACON32m codec.
add_executable(dsacon_tests
  link/test_dsacon_client.cpp
  link/test_dsacon_commands.cpp
  link/test_dsacon_crc.cpp
  link/test_dsacon_frame.cpp
  link/test_dsacon_info.cpp
  link/test_dsacon_packet.cpp
)
target_link_libraries(dsacon_tests PRIVATE sdh_dsacon catch_main)
catch_discover_tests(dsacon_tests TEST_PREFIX "dsacon: ")

# Counts every heap allocation in the process, so it lives in its own binary, left out of
# sanitizer builds (the sanitizers replace malloc themselves).
if(NOT SDH_SANITIZE AND NOT SDH_TSAN)
add_executable(dsacon_allocation_tests link/test_dsacon_allocations.cpp support/allocation_counter.cpp
  support/allocation_counter_check.cpp)
target_include_directories(dsacon_allocation_tests PRIVATE support)
target_link_libraries(dsacon_allocation_tests PRIVATE sdh_dsacon catch_main)
catch_discover_tests(dsacon_allocation_tests TEST_PREFIX "dsacon alloc: ")
endif()
