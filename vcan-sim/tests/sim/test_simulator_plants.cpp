// SPDX-License-Identifier: Apache-2.0
// The plants' own conversions and refusals, directly on the simulator: degrees to radians and
// back, power off, the velocity controllers the physics lacks, the tactile timestamps.
#include "sdh/sim/simulator_joint_plant.hpp"
#include "sdh/sim/simulator_tactile_plant.hpp"

#include "sim_rig.hpp"

#include <catch2/catch.hpp>

#include <algorithm>

using namespace sdh::sim;

TEST_CASE("joint plant hands targets to the physics in radians and reads degrees back") {
  Simulator simulator(test::shipped("wood_block"));
  SimulatorJointPlant plant(simulator);
  plant.set_target_angles_deg({90, -20, 30, 0, 0, -20, 30});
  CHECK(simulator.controller().target_rad(1) == Catch::Detail::Approx(sdh::deg_to_rad(-20.0)));
  const AxisValues start_deg = plant.actual_angles_deg();
  CHECK(start_deg[0] == Catch::Detail::Approx(90.0));
  CHECK(start_deg[1] == Catch::Detail::Approx(-15.0).margin(0.1));
  CHECK(plant.start_move() > 0.0);
  CHECK(plant.axis_states()[1] == sdh::sdh2::AxisState::positioning);
  simulator.step(0.05);
  CHECK(plant.reference_velocities_deg_s()[1] < 0.0);
  plant.stop();
  CHECK(plant.axis_states()[1] == sdh::sdh2::AxisState::idle);
  CHECK(plant.temperatures_c()[kAxisCount + 1] == Catch::Detail::Approx(45.0));
}

TEST_CASE("joint plant: an axis powered off is disabled and keeps its angle as its target") {
  Simulator simulator(test::shipped("wood_block"));
  SimulatorJointPlant plant(simulator);
  AxisFlags powered{};
  powered.fill(true);
  powered[2] = false;
  plant.set_power(powered);
  plant.set_target_angles_deg({90, -20, 40, 0, 0, -20, 40});
  CHECK(plant.axis_states()[2] == sdh::sdh2::AxisState::disabled);
  CHECK(simulator.controller().target_rad(2) == Catch::Detail::Approx(sdh::deg_to_rad(25.0)));
  CHECK(simulator.controller().target_rad(6) == Catch::Detail::Approx(sdh::deg_to_rad(40.0)));
}

TEST_CASE("joint plant: fingers powered off stay where they were, held by their gearboxes") {
  Simulator simulator(test::shipped("wood_block"));
  SimulatorJointPlant plant(simulator);
  const AxisValues before_deg = plant.actual_angles_deg();
  AxisFlags powered{};
  plant.set_power(powered);  // what every SDHLibrary-CPP program's close does
  simulator.step(1.0);
  const AxisValues after_deg = plant.actual_angles_deg();
  for (const std::size_t axis : {1u, 2u, 5u, 6u})
    CHECK(after_deg[axis] == Catch::Detail::Approx(before_deg[axis]).margin(1.0));
}

TEST_CASE("joint plant: an axis powered on again holds where it went while limp") {
  SimConfig config;
  config.servo.unpowered_holding_torque_nm = {0.0, 0.0};  // no gearbox friction: they sag
  Simulator simulator(test::shipped("wood_block"), config);
  SimulatorJointPlant plant(simulator);
  AxisFlags powered{};
  plant.set_power(powered);
  simulator.step(0.5);
  // A limp finger may sag a little past its range; the reference stays within it.
  AxisValues limp_deg = plant.actual_angles_deg();
  for (double& deg : limp_deg) deg = std::clamp(deg, -90.0, 90.0);
  CHECK(limp_deg[1] < -30.0);
  powered.fill(true);
  plant.set_power(powered);
  for (const int axis : {1, 2, 5, 6}) {
    CHECK(sdh::rad_to_deg(simulator.controller().reference_rad(axis)) ==
          Catch::Detail::Approx(limp_deg[static_cast<std::size_t>(axis)]).margin(0.5));
  }
  // Held there, not pulled back to where the reference was before the power went.
  simulator.step(0.2);
  const AxisValues held_deg = plant.actual_angles_deg();
  for (const std::size_t axis : {1u, 2u, 5u, 6u})
    CHECK(held_deg[axis] == Catch::Detail::Approx(limp_deg[axis]).margin(1.0));
}

TEST_CASE("joint plant runs a finger at the velocity the velocity controller is given") {
  Simulator simulator(test::shipped("wood_block"));
  SimulatorJointPlant plant(simulator);
  const AxisValues start_deg = plant.actual_angles_deg();
  plant.set_controller(sdh::sdh2::Controller::velocity_acceleration);
  plant.set_target_accelerations_deg_s2({100, 100, 100, 100, 100, 100, 100});
  plant.set_target_velocities_deg_s({0, 0, -20, 10, 0, 0, 0});
  simulator.step(1.0);  // ramps of 0.2 s and 0.1 s, then 20 °/s and 10 °/s: 18° and 9.5°
  const AxisValues moved_deg = plant.actual_angles_deg();
  CHECK(moved_deg[2] == Catch::Detail::Approx(start_deg[2] - 18.0).margin(1.5));
  CHECK(moved_deg[3] == Catch::Detail::Approx(start_deg[3] + 9.5).margin(0.1));
  CHECK(moved_deg[1] == Catch::Detail::Approx(start_deg[1]).margin(0.5));
  CHECK(plant.axis_states()[2] == sdh::sdh2::AxisState::speed_mode);
  CHECK(plant.reference_velocities_deg_s()[2] == Catch::Detail::Approx(-20.0));
  // An axis powered off does not run, whatever its velocity.
  AxisFlags powered{};
  powered.fill(true);
  powered[3] = false;
  plant.set_power(powered);
  simulator.step(0.5);
  CHECK(plant.actual_angles_deg()[3] == Catch::Detail::Approx(moved_deg[3]).margin(0.01));
  plant.set_target_velocities_deg_s({0, 0, 0, 0, 0, 0, 0});
  simulator.step(0.5);
  CHECK(plant.axis_states()[2] == sdh::sdh2::AxisState::idle);
  // Back in pose mode `m` moves it again.
  plant.set_controller(sdh::sdh2::Controller::pose);
  plant.set_target_velocities_deg_s({40, 40, 40, 40, 40, 40, 40});
  plant.set_target_angles_deg({90, -20, 30, 0, 0, -20, 30});
  CHECK(plant.start_move() > 0.0);
}

TEST_CASE("tactile plant stamps each frame with its nominal time") {
  Simulator simulator(test::shipped("wood_block"));
  SimulatorTactilePlant plant(simulator, SimConfig{}.tactile.frame_rate_hz);
  simulator.step(1.0);
  CHECK(simulator.tactile_frames() == 30);
  CHECK(plant.latest_timestamp_ms() == 1000);
  CHECK(plant.latest_texels().data() == simulator.tactile_frame().data());
}
