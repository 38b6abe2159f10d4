# SPDX-License-Identifier: Apache-2.0
# The operator's client sdh-teleop: the protocol logic in a library for the tests, the ncurses
# view and main in the program.
find_package(CLI11 REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED)
set(CURSES_NEED_NCURSES TRUE)
set(CURSES_NEED_WIDE TRUE)  # UTF-8 on screen: φ, °, arrows
find_package(Curses REQUIRED)

add_library(sdh_client STATIC
  client_options.cpp
  daemon_limits.cpp
  line_splitter.cpp
  one_shot.cpp
  orientation_view.cpp
  pad_calibration.cpp
  receive_lines.cpp
  reconnect_backoff.cpp
  refusal_text.cpp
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
target_link_libraries(sdh_client PRIVATE CLI11::CLI11 sdh_cli nlohmann_json::nlohmann_json sdh_version)

add_executable(sdh-teleop main.cpp interactive.cpp ui_screen.cpp)
target_include_directories(sdh-teleop PRIVATE ${CURSES_INCLUDE_DIRS})
target_link_libraries(sdh-teleop PRIVATE sdh_client ${CURSES_LIBRARIES})
# Component "client": `cmake --install BUILD --component client`, on the hand's PC and on any
# operator's machine that reaches the socket.
include(GNUInstallDirs)
install(TARGETS sdh-teleop RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT client)
