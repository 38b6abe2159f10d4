# The daemon sdh-teleopd, built up piece by piece: its command protocol, configuration and telemetry.
find_package(tomlplusplus REQUIRED)
add_library(sdh_daemon STATIC command_line.cpp config.cpp telemetry.cpp)
target_include_directories(sdh_daemon PUBLIC .)
target_link_libraries(sdh_daemon PUBLIC sdh_core sdh_rt sdh_link tomlplusplus::tomlplusplus)

# Its systemd side: what it tells systemd and journald, and the command socket systemd passes it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
target_sources(sdh_daemon PRIVATE fd_description.cpp journal_log.cpp listen_socket.cpp peer_credentials.cpp
                                  service_notifier.cpp watchdog_gate.cpp)
target_link_libraries(sdh_daemon PRIVATE PkgConfig::LIBSYSTEMD)
