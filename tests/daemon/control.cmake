# SPDX-License-Identifier: Apache-2.0
# The daemon's control tick against the emulator in lockstep, and its allocation count.
# Included from tests/CMakeLists.txt, where catch_main is defined.
set(SDH_DAEMON_TEST_DIR ${CMAKE_CURRENT_LIST_DIR})

add_executable(daemon_control_tests ${SDH_DAEMON_TEST_DIR}/test_control_lockstep.cpp
               ${SDH_DAEMON_TEST_DIR}/test_flight_recorder_lockstep.cpp
               ${SDH_DAEMON_TEST_DIR}/test_turn_queue.cpp ${SDH_DAEMON_TEST_DIR}/test_faults.cpp
               ${SDH_DAEMON_TEST_DIR}/test_command_server.cpp
               ${SDH_DAEMON_TEST_DIR}/test_pad_calibration_lockstep.cpp
               ${SDH_DAEMON_TEST_DIR}/test_joint_plausibility_lockstep.cpp
               ${SDH_DAEMON_TEST_DIR}/test_tactile_stream_lockstep.cpp)
target_compile_definitions(daemon_control_tests PRIVATE
                           SDH_SIM_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/vcan-sim/scenarios")
# sdh_client: the pad calibration takes the daemon's telemetry as `sdh-teleop calibrate` does.
target_link_libraries(daemon_control_tests PRIVATE sdh_lockstep sdh_client catch_main)
catch_discover_tests(daemon_control_tests TEST_PREFIX "daemon control: ")

# The paper's examples in lockstep: whole sessions on every shipped object, a minute of CPU. The
# label keeps them out of the sanitizer pass of CI, which runs everything once more, slower.
add_executable(daemon_turning_tests ${SDH_DAEMON_TEST_DIR}/test_turning_lockstep.cpp)
target_compile_definitions(daemon_turning_tests PRIVATE SDH_SIM_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/vcan-sim/scenarios")
target_link_libraries(daemon_turning_tests PRIVATE sdh_lockstep sdh_acceptance catch_main)
catch_discover_tests(daemon_turning_tests TEST_PREFIX "daemon turning: " PROPERTIES LABELS long TIMEOUT 300)

# Counts every heap allocation in the process, so it lives in its own binary, left out of
# sanitizer builds (the sanitizers replace malloc themselves).
if(NOT SDH_SANITIZE AND NOT SDH_TSAN)
  add_executable(daemon_control_allocation_tests ${SDH_DAEMON_TEST_DIR}/test_control_allocations.cpp
                 ${SDH_DAEMON_TEST_DIR}/../support/allocation_counter.cpp
                 ${SDH_DAEMON_TEST_DIR}/../support/allocation_counter_check.cpp)
  target_compile_definitions(daemon_control_allocation_tests PRIVATE
                             SDH_SIM_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/vcan-sim/scenarios")
  target_include_directories(daemon_control_allocation_tests PRIVATE ${SDH_DAEMON_TEST_DIR}/../support)
  target_link_libraries(daemon_control_allocation_tests PRIVATE sdh_lockstep catch_main)
  catch_discover_tests(daemon_control_allocation_tests TEST_PREFIX "daemon control alloc: ")

  add_executable(daemon_live_allocation_tests ${SDH_DAEMON_TEST_DIR}/test_live_allocations.cpp
                 ${SDH_DAEMON_TEST_DIR}/child_process.cpp ${SDH_DAEMON_TEST_DIR}/../support/allocation_counter.cpp
                 ${SDH_DAEMON_TEST_DIR}/../support/allocation_counter_check.cpp)
  target_compile_definitions(daemon_live_allocation_tests PRIVATE SDH_SIM_PROGRAM="$<TARGET_FILE:sdh-sim>"
                             SDH_SIM_SCENARIO="${CMAKE_SOURCE_DIR}/vcan-sim/scenarios/wood_cylinder.toml")
  target_include_directories(daemon_live_allocation_tests PRIVATE ${SDH_DAEMON_TEST_DIR}/../support)
  target_link_libraries(daemon_live_allocation_tests PRIVATE sdh_daemon catch_main)
  add_dependencies(daemon_live_allocation_tests sdh-sim)
  catch_discover_tests(daemon_live_allocation_tests TEST_PREFIX "daemon live alloc: " PROPERTIES TIMEOUT 120)
endif()

# A log line to a stderr nobody reads fails; it does not kill the daemon (SIGPIPE).
add_test(NAME "daemon: a stderr nobody reads does not stop it"
         COMMAND ${SDH_DAEMON_TEST_DIR}/stderr-without-reader $<TARGET_FILE:sdh-teleopd>)
# Label threads: the tests that run sdh-teleopd's real-time thread and its socket thread together,
# which the ThreadSanitizer pass of CI (.ci/run) runs.
set_tests_properties("daemon: a stderr nobody reads does not stop it" PROPERTIES TIMEOUT 60 LABELS threads)

# The whole stack as three processes: sdh-sim, sdh-teleopd and sdh-teleop, on TCP loopback and on
# vcan through the runner.
set(SDH_END_TO_END ${SDH_DAEMON_TEST_DIR}/sdh-teleopd-end-to-end)
set(SDH_END_TO_END_SCENARIO ${CMAKE_SOURCE_DIR}/vcan-sim/scenarios/wood_cylinder.toml)
add_test(NAME "daemon: end to end on tcp"
         COMMAND ${SDH_END_TO_END} tcp $<TARGET_FILE:sdh-sim> $<TARGET_FILE:sdh-teleopd> $<TARGET_FILE:sdh-teleop>
                 ${SDH_END_TO_END_SCENARIO})
set_tests_properties("daemon: end to end on tcp" PROPERTIES TIMEOUT 300 LABELS threads)
# The shipped file names a real hand's devices (can0, a /dev/serial/by-id/ placeholder), which a
# test machine has not: it checks, and the daemon starts with the serial port missing.
add_test(NAME "daemon: the shipped configuration without the hand's devices"
         COMMAND ${SDH_DAEMON_TEST_DIR}/sdh-teleopd-shipped-config ${PROJECT_SOURCE_DIR}/config/sdh-teleopd.toml
                 $<TARGET_FILE:sdh-teleopd> $<TARGET_FILE:sdh-teleop>)
set_tests_properties("daemon: the shipped configuration without the hand's devices"
                     PROPERTIES TIMEOUT 90 SKIP_RETURN_CODE 77)
# A CAN interface that is not there (or a kernel without CAN): the log says what to check.
add_test(NAME "daemon: a missing CAN interface points at the bring-up"
         COMMAND ${SDH_DAEMON_TEST_DIR}/sdh-teleopd-missing-can ${PROJECT_SOURCE_DIR}/config/sdh-teleopd.toml
                 $<TARGET_FILE:sdh-teleopd> $<TARGET_FILE:sdh-teleop>)
set_tests_properties("daemon: a missing CAN interface points at the bring-up" PROPERTIES TIMEOUT 60)
# The pad calibration as a lab runs it: a pad off its scale under a known weight, calibrate, the
# daemon restarted with the line it printed.
add_test(NAME "daemon: pad calibration with a mis-scaled emulated pad"
         COMMAND ${SDH_DAEMON_TEST_DIR}/sdh-teleopd-pad-calibration $<TARGET_FILE:sdh-sim> $<TARGET_FILE:sdh-teleopd>
                 $<TARGET_FILE:sdh-teleop> ${SDH_END_TO_END_SCENARIO})
set_tests_properties("daemon: pad calibration with a mis-scaled emulated pad" PROPERTIES TIMEOUT 180)
# Nothing moves before an operator asks, by the emulator's record of what it received.
add_test(NAME "daemon: no motion at start, motion after close"
         COMMAND ${SDH_DAEMON_TEST_DIR}/sdh-teleopd-no-motion-at-start $<TARGET_FILE:sdh-sim> $<TARGET_FILE:sdh-teleopd>
                 $<TARGET_FILE:sdh-teleop> ${SDH_END_TO_END_SCENARIO})
set_tests_properties("daemon: no motion at start, motion after close" PROPERTIES TIMEOUT 180 LABELS threads)
# The tactile link on a serial port as a real hand wires it, the emulator's end a pseudo-terminal
# (joints on TCP: no guest): a session, and the USB-serial adapter pulled out and put back.
foreach(mode IN ITEMS session unplug)
  add_test(NAME "daemon: tactile link on a pseudo-terminal, ${mode}"
           COMMAND ${SDH_DAEMON_TEST_DIR}/sdh-teleopd-on-pty ${mode} $<TARGET_FILE:sdh-sim>
                   $<TARGET_FILE:sdh-teleopd> $<TARGET_FILE:sdh-teleop> ${SDH_END_TO_END_SCENARIO})
  set_tests_properties("daemon: tactile link on a pseudo-terminal, ${mode}" PROPERTIES TIMEOUT 180)
endforeach()
# The joint link on a serial port, as an SDH2 is reached on its RS-232 with the CRC16 on binary
# messages, the emulator's end a pseudo-terminal (tactile on TCP): a session, the adapter
# pulled out and put back, and bytes corrupted both ways, which the CRC16 catches.
foreach(mode IN ITEMS session unplug corrupt)
  add_test(NAME "daemon: joint link on a pseudo-terminal, ${mode}"
           COMMAND ${SDH_DAEMON_TEST_DIR}/sdh-teleopd-joints-on-pty ${mode} $<TARGET_FILE:sdh-sim>
                   $<TARGET_FILE:sdh-teleopd> $<TARGET_FILE:sdh-teleop> ${SDH_END_TO_END_SCENARIO})
  set_tests_properties("daemon: joint link on a pseudo-terminal, ${mode}" PROPERTIES TIMEOUT 180)
endforeach()
# Both threads while the joint link is pulled out and put back, and while its bytes are corrupted.
set_tests_properties("daemon: joint link on a pseudo-terminal, unplug" "daemon: joint link on a pseudo-terminal, corrupt"
                     PROPERTIES LABELS threads)
sdh_add_vcan_test(NAME "daemon: end to end on vcan"
                  COMMAND ${SDH_END_TO_END} can $<TARGET_FILE:sdh-sim> $<TARGET_FILE:sdh-teleopd>
                          $<TARGET_FILE:sdh-teleop> ${SDH_END_TO_END_SCENARIO} TIMEOUT 300)
# The emulator's 1 kHz loop in the user-mode guest needs a core of its own: beside other tests on a
# two-core machine it ran so late that the links' staleness limits tripped.
set_tests_properties("vcan: daemon: end to end on vcan" PROPERTIES RUN_SERIAL TRUE)
# The links' faults while an object is held: silence, tactile dropout, byte loss of 1–5% of frames.
sdh_add_vcan_test(NAME "daemon: fault episodes on vcan"
                  COMMAND ${SDH_DAEMON_TEST_DIR}/sdh-teleopd-fault-episodes can $<TARGET_FILE:sdh-sim>
                          $<TARGET_FILE:sdh-teleopd> $<TARGET_FILE:sdh-teleop> ${SDH_END_TO_END_SCENARIO} TIMEOUT 300)
set_tests_properties("vcan: daemon: fault episodes on vcan" PROPERTIES RUN_SERIAL TRUE)
# The joint link's bitrate check on a real CAN controller's netlink record (slcan on a
# pseudo-terminal in the guest; vcan has no bitrate, which the end-to-end test covers).
sdh_add_vcan_test(NAME "daemon: bitrate check on a CAN controller"
                  COMMAND ${SDH_DAEMON_TEST_DIR}/sdh-teleopd-bitrate-check $<TARGET_FILE:sdh-teleopd>
                          $<TARGET_FILE:sdh-teleop> TIMEOUT 120)
set_tests_properties("vcan: daemon: bitrate check on a CAN controller" PROPERTIES SKIP_RETURN_CODE 77)

# The flight recorder's regression dumps of the core (tests/daemon/data/flight, README "Flight
# recorder"): sessions recorded in lockstep, replayed by sdh-replay through this build's core,
# bit for bit.
file(GLOB SDH_FLIGHT_DUMPS ${SDH_DAEMON_TEST_DIR}/data/flight/*.sdhflt)
foreach(dump IN LISTS SDH_FLIGHT_DUMPS)
  get_filename_component(name ${dump} NAME_WE)
  add_test(NAME "replay: ${name} bit for bit" COMMAND sdh-replay --verbose ${dump})
  set_tests_properties("replay: ${name} bit for bit" PROPERTIES TIMEOUT 60)
endforeach()
