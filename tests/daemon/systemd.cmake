# Tests of the daemon's systemd side (src/daemon) and of its units (systemd/), with systemd's own
# tools wherever there is one. Included from tests/CMakeLists.txt, where catch_main is defined.
set(SDH_SYSTEMD_TEST_DIR ${CMAKE_CURRENT_LIST_DIR})

add_executable(daemon_systemd_tests
  ${SDH_SYSTEMD_TEST_DIR}/notify_listener.cpp
  ${SDH_SYSTEMD_TEST_DIR}/test_service_notifier.cpp
  ${SDH_SYSTEMD_TEST_DIR}/test_watchdog_gate.cpp
)
target_link_libraries(daemon_systemd_tests PRIVATE sdh_daemon catch_main)
catch_discover_tests(daemon_systemd_tests TEST_PREFIX "systemd: ")
