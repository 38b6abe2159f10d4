# SPDX-License-Identifier: Apache-2.0
# Tests of the SDH2 codec.
add_executable(sdh2_tests
  link/test_sdh2_commands.cpp
  link/test_sdh2_crc.cpp
  link/test_sdh2_encode.cpp
  link/test_sdh2_exchange.cpp
  link/test_sdh2_hand_encode.cpp
  link/test_sdh2_hand_parser.cpp
  link/test_sdh2_parser.cpp
  link/test_sdh2_text.cpp
)
target_link_libraries(sdh2_tests PRIVATE sdh_sdh2 catch_main)
catch_discover_tests(sdh2_tests TEST_PREFIX "sdh2: ")

# Counts every heap allocation in the process, so it lives in its own binary, left out of
# sanitizer builds (the sanitizers replace malloc themselves).
if(NOT SDH_SANITIZE AND NOT SDH_TSAN)
  add_executable(sdh2_allocation_tests link/test_sdh2_allocations.cpp support/allocation_counter.cpp
  support/allocation_counter_check.cpp)
  target_include_directories(sdh2_allocation_tests PRIVATE support)
  target_link_libraries(sdh2_allocation_tests PRIVATE sdh_sdh2 catch_main)
  catch_discover_tests(sdh2_allocation_tests TEST_PREFIX "sdh2 alloc: ")
endif()
