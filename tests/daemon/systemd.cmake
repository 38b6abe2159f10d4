# SPDX-License-Identifier: Apache-2.0
# Tests of the daemon's systemd side (src/daemon) and of its units (systemd/), with systemd's own
# tools wherever there is one. Included from tests/CMakeLists.txt, where catch_main is defined.
set(SDH_SYSTEMD_TEST_DIR ${CMAKE_CURRENT_LIST_DIR})
find_program(SDH_SYSTEMD_SOCKET_ACTIVATE systemd-socket-activate REQUIRED)

# Small programs that run one piece as the daemon will, for tests that play systemd around them.
add_executable(notifier_probe ${SDH_SYSTEMD_TEST_DIR}/notifier_probe.cpp)
target_link_libraries(notifier_probe PRIVATE sdh_daemon)
add_executable(listen_socket_probe ${SDH_SYSTEMD_TEST_DIR}/listen_socket_probe.cpp)
target_link_libraries(listen_socket_probe PRIVATE sdh_daemon)
add_executable(journal_log_probe ${SDH_SYSTEMD_TEST_DIR}/journal_log_probe.cpp)
target_link_libraries(journal_log_probe PRIVATE sdh_daemon)

add_executable(daemon_systemd_tests
  ${SDH_SYSTEMD_TEST_DIR}/child_process.cpp
  ${SDH_SYSTEMD_TEST_DIR}/notify_listener.cpp
  ${SDH_SYSTEMD_TEST_DIR}/test_journal_log.cpp
  ${SDH_SYSTEMD_TEST_DIR}/test_listen_socket.cpp
  ${SDH_SYSTEMD_TEST_DIR}/test_message_ids.cpp
  ${SDH_SYSTEMD_TEST_DIR}/test_peer_credentials.cpp
  ${SDH_SYSTEMD_TEST_DIR}/test_service_notifier.cpp
  ${SDH_SYSTEMD_TEST_DIR}/test_socket_activation.cpp
  ${SDH_SYSTEMD_TEST_DIR}/test_telemetry_log.cpp
  ${SDH_SYSTEMD_TEST_DIR}/test_units_match_config.cpp
  ${SDH_SYSTEMD_TEST_DIR}/test_watchdog_gate.cpp
  ${SDH_SYSTEMD_TEST_DIR}/test_watchdog_under_systemd.cpp
)
target_compile_definitions(daemon_systemd_tests PRIVATE
  SDH_NOTIFIER_PROBE="$<TARGET_FILE:notifier_probe>"
  SDH_LISTEN_SOCKET_PROBE="$<TARGET_FILE:listen_socket_probe>"
  SDH_SYSTEMD_SOCKET_ACTIVATE="${SDH_SYSTEMD_SOCKET_ACTIVATE}"
  SDH_SYSTEMD_UNIT_DIR="${PROJECT_SOURCE_DIR}/systemd"
  SDH_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
add_dependencies(daemon_systemd_tests notifier_probe listen_socket_probe)
target_link_libraries(daemon_systemd_tests PRIVATE sdh_daemon catch_main)
catch_discover_tests(daemon_systemd_tests TEST_PREFIX "systemd: ")

add_test(NAME "systemd: journal_log on a private journald"
         COMMAND ${SDH_SYSTEMD_TEST_DIR}/journal-on-journald $<TARGET_FILE:journal_log_probe>)
set_tests_properties("systemd: journal_log on a private journald" PROPERTIES TIMEOUT 60 SKIP_RETURN_CODE 77)
add_test(NAME "systemd: the journal catalog as journalctl reads it"
         COMMAND ${SDH_SYSTEMD_TEST_DIR}/journal-catalog ${PROJECT_SOURCE_DIR}/systemd/sdh-teleop.catalog
                 ${PROJECT_SOURCE_DIR}/src/daemon/message_ids.hpp)
set_tests_properties("systemd: the journal catalog as journalctl reads it" PROPERTIES TIMEOUT 60)

# The units with systemd-analyze: verify (ExecStart= runs the daemon's binary once it is built;
# until then a program of this project, since verify only checks that it exists), and the
# exposure figure the README records (in tenths); then an installation on a temporary root.
if(TARGET sdh-teleopd)
  set(sdh_unit_program sdh-teleopd)
else()
  set(sdh_unit_program notifier_probe)
endif()
add_test(NAME "systemd: units pass systemd-analyze verify"
         COMMAND ${SDH_SYSTEMD_TEST_DIR}/units-verify ${PROJECT_SOURCE_DIR}/systemd
                 $<TARGET_FILE:${sdh_unit_program}>)
add_test(NAME "systemd: service exposure at most 1.9"
         COMMAND ${SDH_SYSTEMD_TEST_DIR}/units-security ${PROJECT_SOURCE_DIR}/systemd 19)
add_test(NAME "systemd: the CAN .network file as systemd-networkd reads it"
         COMMAND ${SDH_SYSTEMD_TEST_DIR}/network-verify ${PROJECT_SOURCE_DIR}/systemd/80-sdh-teleop-can0.network)
set_tests_properties("systemd: the CAN .network file as systemd-networkd reads it" PROPERTIES TIMEOUT 60
                     SKIP_RETURN_CODE 77)
add_test(NAME "systemd: cmake --install then sysusers, tmpfiles and enable on a temporary root"
         COMMAND ${SDH_SYSTEMD_TEST_DIR}/install-on-temp-root ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties("systemd: units pass systemd-analyze verify" "systemd: service exposure at most 1.9"
                     "systemd: cmake --install then sysusers, tmpfiles and enable on a temporary root"
                     PROPERTIES TIMEOUT 60)

# The daemon itself under a stand-in systemd: socket activation, READY, STATUS, watchdog pings and
# STOPPING, against the emulator on TCP.
add_executable(notify-recorder ${SDH_SYSTEMD_TEST_DIR}/notify_recorder.cpp ${SDH_SYSTEMD_TEST_DIR}/notify_listener.cpp)
add_test(NAME "systemd: sdh-teleopd under a stand-in systemd"
         COMMAND ${SDH_SYSTEMD_TEST_DIR}/sdh-teleopd-under-systemd $<TARGET_FILE:sdh-sim> $<TARGET_FILE:sdh-teleopd>
                 $<TARGET_FILE:sdh-teleop> $<TARGET_FILE:notify-recorder>
                 ${PROJECT_SOURCE_DIR}/vcan-sim/scenarios/wood_cylinder.toml)
set_tests_properties("systemd: sdh-teleopd under a stand-in systemd" PROPERTIES TIMEOUT 180)
