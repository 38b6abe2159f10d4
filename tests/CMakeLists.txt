# SPDX-License-Identifier: Apache-2.0
find_package(Catch2 2.13 REQUIRED)
include(Catch)

# Catch2's main is slow to compile; build it once for every test binary.
add_library(catch_main OBJECT catch_main.cpp)
target_link_libraries(catch_main PUBLIC Catch2::Catch2)

add_executable(core_tests
  core/test_acceptance.cpp
  core/test_contact_geometry.cpp
  core/test_core_scenario.cpp
  core/test_friction.cpp
  core/test_kinematics.cpp
  core/test_params.cpp
  core/test_sdh_axes.cpp
  core/test_state_machine.cpp
  core/test_strategy.cpp
  core/test_slip.cpp
  core/test_slip_handling.cpp
  core/test_tactile.cpp
)
target_link_libraries(core_tests PRIVATE sdh_core sdh_test_support sdh_acceptance catch_main)
catch_discover_tests(core_tests TEST_PREFIX "core: ")

# Counts every heap allocation in the process, so it lives in its own binary. The sanitizers
# replace malloc themselves, so this one is left out of sanitizer builds.
if(NOT SDH_SANITIZE AND NOT SDH_TSAN)
add_executable(core_allocation_tests core/test_allocations.cpp support/allocation_counter.cpp
  support/allocation_counter_check.cpp)
target_link_libraries(core_allocation_tests PRIVATE sdh_core sdh_test_support catch_main)
catch_discover_tests(core_allocation_tests TEST_PREFIX "alloc: ")
endif()

# The hand links' codecs and transports.
add_executable(link_tests link/test_bus_decoder.cpp link/test_byte_queue.cpp link/test_can_stream.cpp
  link/test_can_link_info.cpp link/test_can_socket_messages.cpp link/test_candump_log.cpp link/test_serial_channel.cpp
  link/test_tcp_channel.cpp)
target_compile_definitions(link_tests PRIVATE SDH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/link/data")
target_include_directories(link_tests PRIVATE support daemon)
target_link_libraries(link_tests PRIVATE sdh_transport sdh_bus_decoder catch_main)
catch_discover_tests(link_tests TEST_PREFIX "link: ")
# Counts every heap allocation in the process, so it lives in its own binary, left out of
# sanitizer builds (the sanitizers replace malloc themselves).
if(NOT SDH_SANITIZE AND NOT SDH_TSAN)
  add_executable(serial_allocation_tests link/test_serial_allocations.cpp support/allocation_counter.cpp
    support/allocation_counter_check.cpp)
  target_include_directories(serial_allocation_tests PRIVATE support daemon)
  target_link_libraries(serial_allocation_tests PRIVATE sdh_transport catch_main)
  catch_discover_tests(serial_allocation_tests TEST_PREFIX "serial alloc: ")
endif()
include(link/sdh2.cmake)
include(link/dsacon.cmake)
include(vcan/vcan.cmake)

# The CAN transport on the real kernel CAN stack.
add_executable(vcan_link_tests vcan/test_can_link.cpp)
target_link_libraries(vcan_link_tests PRIVATE sdh_transport catch_main)
sdh_add_vcan_test(NAME "CAN transport" COMMAND vcan_link_tests)
sdh_add_vcan_test(NAME "sdh-candump on live traffic" COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vcan/sdh-candump-live
                  $<TARGET_FILE:sdh-candump>)

# Real-time support.
add_executable(rt_tests rt/test_rt.cpp)
target_link_libraries(rt_tests PRIVATE sdh_rt catch_main)
# The SPSC queue across two threads is what carries everything between the daemon's two threads:
# label threads, for the ThreadSanitizer pass of CI (.ci/run).
catch_discover_tests(rt_tests TEST_SPEC "~[threads]" TEST_PREFIX "rt: ")
catch_discover_tests(rt_tests TEST_SPEC "[threads]" TEST_PREFIX "rt: " PROPERTIES LABELS threads)
include(${CMAKE_SOURCE_DIR}/bench/tests/loop_latency_tests.cmake)
include(${CMAKE_SOURCE_DIR}/vcan-sim/tests/physics/physics_tests.cmake)

# The daemon's pieces.
add_executable(daemon_tests daemon/test_bitrate_check.cpp daemon/test_command_line.cpp daemon/test_config.cpp
  daemon/test_fault_table.cpp daemon/test_flight_recorder.cpp daemon/test_hand_transport.cpp daemon/test_joint_reading_gate.cpp daemon/test_pace.cpp
  daemon/test_tactile_frame_gate.cpp
  daemon/test_telemetry.cpp)
target_compile_definitions(daemon_tests PRIVATE SDH_CONFIG_DIR="${CMAKE_SOURCE_DIR}/config"
                                                SDH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_include_directories(daemon_tests PRIVATE support)
target_link_libraries(daemon_tests PRIVATE sdh_daemon catch_main)
catch_discover_tests(daemon_tests TEST_PREFIX "daemon: ")
include(daemon/systemd.cmake)
include(${CMAKE_SOURCE_DIR}/vcan-sim/tests/servers/servers_tests.cmake)
include(${CMAKE_SOURCE_DIR}/vcan-sim/tests/sim/sim_tests.cmake)
include(daemon/control.cmake)
include(client/client_tests.cmake)
include(robustness/robustness.cmake)
include(demo/demo.cmake)
include(cli/cli.cmake)
include(man/man.cmake)
include(package/package.cmake)
include(format/format.cmake)

# What the tests labelled threads run (the daemon's real-time and socket threads together, and the
# queue between them), and nothing else: the ThreadSanitizer pass of CI (.ci/run) builds just this.
add_custom_target(threads_tests)
add_dependencies(threads_tests rt_tests sdh-teleopd sdh-replay sdh-sim sdh-teleop)
