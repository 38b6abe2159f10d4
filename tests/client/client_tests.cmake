# Unit tests of the operator's client sdh-teleop. Included from tests/CMakeLists.txt, where
# catch_main is defined.
set(SDH_CLIENT_TEST_DIR ${CMAKE_CURRENT_LIST_DIR})

add_executable(client_tests
  ${SDH_CLIENT_TEST_DIR}/test_client_options.cpp
  ${SDH_CLIENT_TEST_DIR}/test_line_splitter.cpp
  ${SDH_CLIENT_TEST_DIR}/test_reply.cpp
  ${SDH_CLIENT_TEST_DIR}/test_telemetry_csv.cpp
  ${SDH_CLIENT_TEST_DIR}/test_telemetry_record.cpp
  ${SDH_CLIENT_TEST_DIR}/test_ui_model.cpp
)
target_link_libraries(client_tests PRIVATE sdh_client catch_main)
catch_discover_tests(client_tests TEST_PREFIX "client: ")
