# SPDX-License-Identifier: Apache-2.0
# Seeded randomized episodes on the lockstep rig and the robustness figures; shared by
# sdh-robustness (scripts/robustness) and its ctest tests.
add_library(sdh_robustness STATIC episode_plan.cpp episode.cpp figures.cpp press_log.cpp)
target_include_directories(sdh_robustness PUBLIC .)
target_link_libraries(sdh_robustness PUBLIC sdh_lockstep sdh_acceptance)

find_package(CLI11 REQUIRED CONFIG)
find_package(Threads REQUIRED)
add_executable(sdh-robustness robustness_main.cpp)
target_link_libraries(sdh-robustness PRIVATE sdh_robustness CLI11::CLI11 sdh_cli Threads::Threads sdh_version)

# Component "sim", beside the emulator whose physics its episodes run on.
include(GNUInstallDirs)
install(TARGETS sdh-robustness RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT sim)
