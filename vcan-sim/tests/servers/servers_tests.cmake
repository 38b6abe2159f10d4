# SPDX-License-Identifier: Apache-2.0
# Tests of the emulator's protocol servers. Included from tests/CMakeLists.txt, where catch_main
# and sdh_add_vcan_test() are defined.
set(SDH_SERVERS_TEST_DIR ${CMAKE_CURRENT_LIST_DIR})

add_executable(sim_servers_tests
  ${SDH_SERVERS_TEST_DIR}/test_can_error_window.cpp
  ${SDH_SERVERS_TEST_DIR}/test_dsacon_server.cpp
  ${SDH_SERVERS_TEST_DIR}/test_fault_channel.cpp
  ${SDH_SERVERS_TEST_DIR}/test_host_session.cpp
  ${SDH_SERVERS_TEST_DIR}/test_pty_session.cpp
  ${SDH_SERVERS_TEST_DIR}/test_sdh2_server.cpp
  ${SDH_SERVERS_TEST_DIR}/test_sdh2_server_crc.cpp
  ${SDH_SERVERS_TEST_DIR}/test_tcp_session.cpp
)
target_include_directories(sim_servers_tests PRIVATE ${SDH_SERVERS_TEST_DIR} ${SDH_SERVERS_TEST_DIR}/../../../tests/link
                           ${SDH_SERVERS_TEST_DIR}/../../../tests/daemon)
target_link_libraries(sim_servers_tests PRIVATE sdh_sim_servers catch_main)
catch_discover_tests(sim_servers_tests TEST_PREFIX "sim-servers: ")

# The same sessions on the kernel CAN stack, through the vcan runner.
add_executable(sim_servers_vcan_tests ${SDH_SERVERS_TEST_DIR}/test_vcan_session.cpp)
target_include_directories(sim_servers_vcan_tests PRIVATE ${SDH_SERVERS_TEST_DIR})
target_link_libraries(sim_servers_vcan_tests PRIVATE sdh_sim_servers catch_main)
sdh_add_vcan_test(NAME "sim-servers: sessions and error frames on CAN" COMMAND sim_servers_vcan_tests TIMEOUT 120)

# Counts every heap allocation in the process, so it lives in its own binary, left out of
# sanitizer builds (the sanitizers replace malloc themselves).
if(NOT SDH_SANITIZE AND NOT SDH_TSAN)
  add_executable(sim_servers_allocation_tests ${SDH_SERVERS_TEST_DIR}/test_allocations.cpp
                 ${SDH_SERVERS_TEST_DIR}/../../../tests/support/allocation_counter.cpp)
  target_include_directories(sim_servers_allocation_tests PRIVATE ${SDH_SERVERS_TEST_DIR}
                             ${SDH_SERVERS_TEST_DIR}/../../../tests/support)
  target_link_libraries(sim_servers_allocation_tests PRIVATE sdh_sim_servers catch_main)
  catch_discover_tests(sim_servers_allocation_tests TEST_PREFIX "sim-servers alloc: ")
endif()
