# The operator's client sdh-teleop: the protocol logic in a library for the tests.
find_package(nlohmann_json 3 REQUIRED)

add_library(sdh_client STATIC
  line_splitter.cpp
  reply.cpp
  reply_matcher.cpp
  request.cpp
  telemetry_csv.cpp
  telemetry_record.cpp
  ui_model.cpp
)
target_include_directories(sdh_client PUBLIC .)
target_link_libraries(sdh_client PRIVATE nlohmann_json::nlohmann_json)
