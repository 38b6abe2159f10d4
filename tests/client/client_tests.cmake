# SPDX-License-Identifier: Apache-2.0
# Tests of the operator's client sdh-teleop: its protocol pieces and view model as unit tests,
# and the program end to end against a scripted fake daemon. Included from tests/CMakeLists.txt,
# where catch_main is defined.
set(SDH_CLIENT_TEST_DIR ${CMAKE_CURRENT_LIST_DIR})
find_package(Threads REQUIRED)  # the fake daemon plays its script on a thread

add_executable(client_tests
  ${SDH_CLIENT_TEST_DIR}/test_client_options.cpp
  ${SDH_CLIENT_TEST_DIR}/test_daemon_limits.cpp
  ${SDH_CLIENT_TEST_DIR}/test_line_splitter.cpp
  ${SDH_CLIENT_TEST_DIR}/test_pad_calibration.cpp
  ${SDH_CLIENT_TEST_DIR}/test_reconnect_backoff.cpp
  ${SDH_CLIENT_TEST_DIR}/test_refusal_text.cpp
  ${SDH_CLIENT_TEST_DIR}/test_reply.cpp
  ${SDH_CLIENT_TEST_DIR}/test_telemetry_csv.cpp
  ${SDH_CLIENT_TEST_DIR}/test_telemetry_record.cpp
  ${SDH_CLIENT_TEST_DIR}/test_ui_model.cpp
)
target_link_libraries(client_tests PRIVATE sdh_client sdh_version sdh_acceptance catch_main)
catch_discover_tests(client_tests TEST_PREFIX "client: ")

add_executable(client_e2e_tests
  ${SDH_CLIENT_TEST_DIR}/client_process.cpp
  ${SDH_CLIENT_TEST_DIR}/fake_daemon.cpp
  ${SDH_CLIENT_TEST_DIR}/test_plot_capture.cpp
  ${SDH_CLIENT_TEST_DIR}/test_sdh_teleop.cpp
  ${SDH_CLIENT_TEST_DIR}/test_tui_tmux.cpp
)
target_compile_definitions(client_e2e_tests PRIVATE SDH_TELEOP_BINARY="$<TARGET_FILE:sdh-teleop>"
                           SDH_PLOT_SESSION="${CMAKE_SOURCE_DIR}/tools/demo/plot-session")
target_link_libraries(client_e2e_tests PRIVATE catch_main Threads::Threads)
add_dependencies(client_e2e_tests sdh-teleop)
catch_discover_tests(client_e2e_tests TEST_PREFIX "client e2e: ")
