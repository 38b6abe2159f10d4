# SPDX-License-Identifier: Apache-2.0
# The core alone on a scripted session against the quasi-static test plant: every event, and a summary.
add_executable(sdh-core-scenario core_scenario_main.cpp)
target_link_libraries(sdh-core-scenario PRIVATE sdh_core sdh_test_support)

# Reading candump logs and decoding the bus's two streams; shared by sdh-candump and its tests.
add_library(sdh_bus_decoder STATIC candump_log.cpp bus_decoder.cpp)
target_include_directories(sdh_bus_decoder PUBLIC .)
target_link_libraries(sdh_bus_decoder PUBLIC sdh_transport sdh_sdh2 sdh_dsacon)

# What the SDH2's CAN bus says, from a candump log or live.
add_executable(sdh-candump sdh_candump_main.cpp)
target_link_libraries(sdh-candump PRIVATE sdh_bus_decoder sdh_version sdh_cli)
add_subdirectory(robustness)

# The main job's operator session in lockstep with every tick's telemetry, for scripts/pace.
find_package(CLI11 REQUIRED CONFIG)
add_executable(sdh-pace-session pace/pace_session_main.cpp)
target_link_libraries(sdh-pace-session PRIVATE sdh_lockstep sdh_acceptance CLI11::CLI11)

# Component "tools": `cmake --install BUILD --component tools`, for whoever looks at a hand's bus.
include(GNUInstallDirs)
install(TARGETS sdh-candump RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tools)
