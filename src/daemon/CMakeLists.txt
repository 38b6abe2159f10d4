# The daemon sdh-teleopd: its command protocol, configuration, telemetry, hand links and the
# control tick, as a library the program and the tests share.
find_package(tomlplusplus REQUIRED)
add_library(sdh_daemon STATIC command_line.cpp command_server.cpp config.cpp control_thread.cpp control_tick.cpp faults.cpp hand_transport.cpp joint_link.cpp reply_text.cpp
  tactile_link.cpp telemetry.cpp turn_queue.cpp)
target_include_directories(sdh_daemon PUBLIC .)
target_link_libraries(sdh_daemon PUBLIC sdh_core sdh_rt sdh_link sdh_sdh2 sdh_dsacon sdh_transport
  tomlplusplus::tomlplusplus)
