# SPDX-License-Identifier: Apache-2.0
# The daemon sdh-teleopd: its command protocol, configuration, telemetry, hand links and the
# control tick, as a library the program and the tests share.
find_package(tomlplusplus REQUIRED)
add_library(sdh_daemon STATIC bitrate_check.cpp command_line.cpp command_server.cpp config.cpp control_thread.cpp
  control_tick.cpp dump_writer.cpp faults.cpp flight_file.cpp flight_recorder.cpp hand_transport.cpp joint_link.cpp
  joint_reading_gate.cpp pace.cpp reply_text.cpp socket_settings.cpp tactile_frame_gate.cpp tactile_link.cpp telemetry.cpp turn_queue.cpp)
target_include_directories(sdh_daemon PUBLIC .)
target_link_libraries(sdh_daemon PUBLIC sdh_core sdh_rt sdh_link sdh_sdh2 sdh_dsacon sdh_transport
  tomlplusplus::tomlplusplus)
target_link_libraries(sdh_daemon PRIVATE sdh_version)

# Its systemd side: what it tells systemd and journald, and the command socket systemd passes it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
target_sources(sdh_daemon PRIVATE fd_description.cpp journal_log.cpp listen_socket.cpp peer_credentials.cpp
                                  service_notifier.cpp telemetry_log.cpp watchdog_gate.cpp)
target_link_libraries(sdh_daemon PRIVATE PkgConfig::LIBSYSTEMD)

# The program.
include(GNUInstallDirs)
find_package(CLI11 REQUIRED CONFIG)
add_executable(sdh-teleopd sdh_teleopd_main.cpp)
target_link_libraries(sdh-teleopd PRIVATE sdh_daemon sdh_cli sdh_version)
install(TARGETS sdh-teleopd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT service)

# The flight recorder's replay: a dump run back through the core, compared bit for bit.
add_executable(sdh-replay sdh_replay_main.cpp)
target_link_libraries(sdh-replay PRIVATE sdh_daemon sdh_cli sdh_version)
install(TARGETS sdh-replay RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT service)
