# SPDX-License-Identifier: Apache-2.0
# The emulator's physics and sensor tests; included from tests/CMakeLists.txt, where catch_main
# is defined.
set(SIM_TEST_DIR ${CMAKE_SOURCE_DIR}/vcan-sim/tests/physics)
add_executable(sim_physics_tests
  ${SIM_TEST_DIR}/test_scenario.cpp
  ${SIM_TEST_DIR}/test_pose_controller.cpp
  ${SIM_TEST_DIR}/test_tactile_synth.cpp
  ${SIM_TEST_DIR}/test_geometry.cpp
  ${SIM_TEST_DIR}/test_grasp.cpp
  ${SIM_TEST_DIR}/test_truth.cpp
)
target_compile_definitions(sim_physics_tests PRIVATE SDH_SIM_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/vcan-sim/scenarios")
target_link_libraries(sim_physics_tests PRIVATE sdh_sim catch_main)
catch_discover_tests(sim_physics_tests TEST_PREFIX "sim: ")
