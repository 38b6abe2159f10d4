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
  for (const std::size_t axis : {1u, 2u, 5u, 6u}) CHECK(after_deg[axis] == Catch::Detail::Approx(before_deg[axis]).margin(1.0));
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
  for (const std::size_t axis : {1u, 2u, 5u, 6u}) CHECK(held_deg[axis] == Catch::Detail::Approx(limp_deg[axis]).margin(1.0));
}

TEST_CASE("joint plant refuses the velocity controllers and stays in pose mode") {
  Simulator simulator(test::shipped("wood_block"));
  SimulatorJointPlant plant(simulator);
  plant.set_controller(sdh::sdh2::Controller::pose);
  CHECK(plant.controller_refusals() == 0);
  plant.set_controller(sdh::sdh2::Controller::velocity);
  plant.set_controller(sdh::sdh2::Controller::velocity_acceleration);
  CHECK(plant.controller_refusals() == 2);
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
