# SPDX-License-Identifier: Apache-2.0
# The hand emulator assembled: the physics behind the protocol servers' plant interfaces, and
# the sdh-sim program that runs them live on CAN or TCP.
add_library(sdh_sim_plants STATIC
  src/simulator_joint_plant.cpp
  src/simulator_tactile_plant.cpp
)
target_include_directories(sdh_sim_plants PUBLIC include)
target_link_libraries(sdh_sim_plants PUBLIC sdh_sim sdh_sim_servers)

# Ground truth off the paced loop: the writer thread, the file and the Unix socket's readers.
add_library(sdh_sim_truth_out STATIC src/truth_socket.cpp src/truth_writer.cpp)
target_include_directories(sdh_sim_truth_out PUBLIC include)
target_link_libraries(sdh_sim_truth_out PUBLIC sdh_sim sdh_rt)

add_library(sdh_sim_options STATIC src/sim_options.cpp)
target_include_directories(sdh_sim_options PUBLIC include)
target_link_libraries(sdh_sim_options PRIVATE sdh_cli sdh_version)

add_executable(sdh-sim sdh_sim_main.cpp)
target_link_libraries(sdh-sim PRIVATE sdh_sim_plants sdh_sim_options sdh_sim_truth_out sdh_version)

# Component "sim": `cmake --install BUILD --component sim`, the emulator with the shipped
# scenarios (each one file, naming nothing else) in PREFIX/share/sdh-teleop/scenarios.
include(GNUInstallDirs)
install(TARGETS sdh-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT sim)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/vcan-sim/scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/sdh-teleop/scenarios
        COMPONENT sim FILES_MATCHING PATTERN "*.toml")
