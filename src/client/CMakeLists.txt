# The operator's client sdh-teleop: the protocol logic in a library for the tests.
find_package(CLI11 REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED)

add_library(sdh_client STATIC
  client_options.cpp
  line_splitter.cpp
  receive_lines.cpp
  reply.cpp
  reply_matcher.cpp
  request.cpp
  stop_signals.cpp
  telemetry_csv.cpp
  telemetry_record.cpp
  ui_model.cpp
  unix_connection.cpp
)
target_include_directories(sdh_client PUBLIC .)
target_link_libraries(sdh_client PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)
