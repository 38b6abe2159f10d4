# SPDX-License-Identifier: Apache-2.0
# Tests of the assembled emulator: the plants over the real physics in lockstep, the sdh-sim
# command line, and sdh-sim live on vcan and TCP. Included from tests/CMakeLists.txt, where
# catch_main and sdh_add_vcan_test() are defined.
set(SDH_SIM_TEST_DIR ${CMAKE_CURRENT_LIST_DIR})
set(SDH_SIM_SCENARIOS ${SDH_SIM_TEST_DIR}/../../scenarios)

add_executable(sim_plant_tests ${SDH_SIM_TEST_DIR}/test_lockstep_session.cpp ${SDH_SIM_TEST_DIR}/test_sim_options.cpp
               ${SDH_SIM_TEST_DIR}/test_sdhlibrary_transcripts.cpp ${SDH_SIM_TEST_DIR}/test_simulator_plants.cpp
               ${SDH_SIM_TEST_DIR}/test_truth_socket.cpp ${SDH_SIM_TEST_DIR}/test_truth_writer.cpp)
# The transcripts of SDHLibrary-CPP's demos against sdh-sim (scripts/sdhlibrary-demos --record).
target_compile_definitions(sim_plant_tests PRIVATE SDH_SIM_SCENARIO_DIR="${SDH_SIM_SCENARIOS}"
                           SDH_SIM_TRANSCRIPT_DIR="${SDH_SIM_TEST_DIR}/data")
target_include_directories(sim_plant_tests PRIVATE ${SDH_SIM_TEST_DIR}/../servers ${SDH_SIM_TEST_DIR}/../physics)
target_link_libraries(sim_plant_tests PRIVATE sdh_sim_plants sdh_sim_options sdh_sim_truth_out catch_main)
catch_discover_tests(sim_plant_tests TEST_PREFIX "sdh-sim: ")

sdh_add_vcan_test(NAME "sdh-sim on vcan" COMMAND ${SDH_SIM_TEST_DIR}/sdh-sim-on-vcan $<TARGET_FILE:sdh-sim>
                  ${SDH_SIM_SCENARIOS}/wood_block.toml TIMEOUT 120)
sdh_add_vcan_test(NAME "sdh-sim error frames on vcan" COMMAND ${SDH_SIM_TEST_DIR}/sdh-sim-error-frames
                  $<TARGET_FILE:sdh-sim> ${SDH_SIM_SCENARIOS}/wood_block.toml TIMEOUT 120)

add_test(NAME "sdh-sim: on tcp loopback"
         COMMAND ${SDH_SIM_TEST_DIR}/sdh-sim-on-tcp $<TARGET_FILE:sdh-sim> ${SDH_SIM_SCENARIOS}/wood_block.toml)
set_tests_properties("sdh-sim: on tcp loopback" PROPERTIES TIMEOUT 60)
add_test(NAME "sdh-sim: silent in a window and between two SIGUSR1, then answers"
         COMMAND ${SDH_SIM_TEST_DIR}/sdh-sim-silence $<TARGET_FILE:sdh-sim> ${SDH_SIM_SCENARIOS}/wood_block.toml)
set_tests_properties("sdh-sim: silent in a window and between two SIGUSR1, then answers" PROPERTIES TIMEOUT 60)
add_test(NAME "sdh-sim: exit statuses" COMMAND ${SDH_SIM_TEST_DIR}/sdh-sim-exit-statuses $<TARGET_FILE:sdh-sim>
         ${SDH_SIM_SCENARIOS}/wood_block.toml)
set_tests_properties("sdh-sim: exit statuses" PROPERTIES TIMEOUT 60)

# sdh-sim live on TCP loopback as a child process, driven by the daemon's own link code.
# nlohmann-json reads the truth lines back as JSON.
find_package(nlohmann_json 3 REQUIRED)
add_executable(sim_live_tests ${SDH_SIM_TEST_DIR}/live_sim.cpp ${SDH_SIM_TEST_DIR}/test_live_tactile.cpp
               ${SDH_SIM_TEST_DIR}/test_live_truth.cpp)
target_compile_definitions(sim_live_tests PRIVATE SDH_SIM_SCENARIO_DIR="${SDH_SIM_SCENARIOS}"
                           SDH_SIM_BINARY="$<TARGET_FILE:sdh-sim>")
target_include_directories(sim_live_tests PRIVATE ${SDH_SIM_TEST_DIR}/../physics)
target_link_libraries(sim_live_tests PRIVATE sdh_dsacon sdh_sdh2 sdh_transport sdh_sim nlohmann_json::nlohmann_json
                      catch_main)
add_dependencies(sim_live_tests sdh-sim)
catch_discover_tests(sim_live_tests TEST_PREFIX "sdh-sim live: " PROPERTIES TIMEOUT 60)
