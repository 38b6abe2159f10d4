// SPDX-License-Identifier: Apache-2.0
// The SDH2 pose controller's coordinated moves, alone and driving the simulated fingers.

#include "sim_rig.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using Catch::Detail::Approx;
using namespace sdh;
using namespace sdh::sim;
using namespace sdh::sim::test;

namespace {

const std::array<double, kAxes> kStart{deg_to_rad(90.0), 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
const std::array<double, kAxes> kTarget{deg_to_rad(90.0), deg_to_rad(-40.0), deg_to_rad(10.0), deg_to_rad(5.0), 0.0,
                                        deg_to_rad(30.0), deg_to_rad(-60.0)};

}  // namespace

TEST_CASE("A coordinated move brings every axis to its target at the same time within its limits") {
  for (VelocityProfile profile : {VelocityProfile::sin_squared, VelocityProfile::ramp}) {
    CAPTURE(static_cast<int>(profile));
    PoseController pc(sdh2_axis_limits(), kStart);
    pc.set_profile(profile);
    pc.set_targets(kTarget);
    pc.start_move();
    const double duration = pc.move_duration_s();
    REQUIRE(duration > 0.1);
    const double dt = 0.0005;
    std::array<double, kAxes> last_v{};
    std::array<double, kAxes> peak_v{};
    std::array<double, kAxes> peak_a{};
    for (double t = dt; t < duration - 1e-9; t += dt) {
      pc.advance(dt);
      for (int a = 0; a < kAxes; ++a) {
        const double v = pc.reference_velocity_rad_s(a);
        peak_v[a] = std::max(peak_v[a], std::abs(v));
        peak_a[a] = std::max(peak_a[a], std::abs(v - last_v[a]) / dt);
        last_v[a] = v;
        if (kTarget[a] != kStart[a]) CHECK(pc.state(a) == AxisState::positioning);
      }
    }
    pc.advance(dt);
    bool some_axis_at_a_limit = false;
    for (int a = 0; a < kAxes; ++a) {
      CAPTURE(a);
      CHECK(pc.reference_rad(a) == Approx(kTarget[a]).margin(1e-12));
      CHECK(pc.state(a) == AxisState::idle);
      const AxisLimits& l = pc.limits()[a];
      CHECK(peak_v[a] <= l.velocity_rad_s * 1.001);
      CHECK(peak_a[a] <= l.acceleration_rad_s2 * 1.01);
      some_axis_at_a_limit =
          some_axis_at_a_limit || peak_v[a] > 0.97 * l.velocity_rad_s || peak_a[a] > 0.97 * l.acceleration_rad_s2;
    }
    // The move is as short as the slowest axis allows.
    CHECK(some_axis_at_a_limit);
  }
}

TEST_CASE("Half way through a sin-squared move every axis is half way") {
  PoseController pc(sdh2_axis_limits(), kStart);
  pc.set_targets(kTarget);
  pc.start_move();
  const double half = 0.5 * pc.move_duration_s();
  for (double t = 0.0; t < half - 1e-9; t += 0.001) pc.advance(std::min(0.001, half - t));
  for (int a = 0; a < kAxes; ++a) {
    CHECK(pc.reference_rad(a) == Approx(0.5 * (kStart[a] + kTarget[a])).margin(1e-3));
  }
}

TEST_CASE("Lower velocities set by the host make the move longer") {
  PoseController pc(sdh2_axis_limits(), kStart);
  pc.set_targets(kTarget);
  const double fast_s = pc.start_move();
  PoseController slow(sdh2_axis_limits(), kStart);
  slow.set_targets(kTarget);
  slow.set_velocities({0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1});
  const double slow_s = slow.start_move();
  CHECK(slow_s > 2.0 * fast_s);
  // The largest distance (axis 6, 60°) at the sin² profile's peak 2d/T = 0.1 rad/s.
  CHECK(slow_s == Approx(2.0 * deg_to_rad(60.0) / 0.1));
}

TEST_CASE("Targets are clamped to the axis limits") {
  PoseController pc(sdh2_axis_limits(), kStart);
  pc.set_targets({deg_to_rad(120.0), deg_to_rad(-100.0), deg_to_rad(95.0), 0.0, 0.0, 0.0, 0.0});
  CHECK(pc.target_rad(0) == Approx(deg_to_rad(90.0)));
  CHECK(pc.target_rad(1) == Approx(deg_to_rad(-90.0)));
  CHECK(pc.target_rad(2) == Approx(deg_to_rad(90.0)));
}

TEST_CASE("The simulated fingers follow a move and report it through their encoders") {
  Simulator sim(shipped("wood_block"));
  const std::array<double, kAxes> open{deg_to_rad(90.0),  deg_to_rad(-30.0), deg_to_rad(45.0), 0.0, 0.0,
                                       deg_to_rad(-25.0), deg_to_rad(40.0)};
  sim.set_targets(open);
  sim.start_move();
  const double duration = sim.controller().move_duration_s();
  double peak_speed = 0.0;
  for (double t = 0.0; t < duration; t += 0.01) {
    sim.step(0.01);
    const JointReadings r = sim.joint_readings();
    if (t + 0.02 < duration) CHECK(r.state[1] == AxisState::positioning);
    peak_speed = std::max(peak_speed, std::abs(r.velocity_rad_s[2]));
  }
  run(sim, 0.3);
  const JointReadings r = sim.joint_readings();
  for (int a : {1, 2, 5, 6}) {
    CAPTURE(a);
    CHECK(r.state[a] == AxisState::idle);
    CHECK(r.angle_rad[a] == Approx(open[a]).margin(deg_to_rad(0.3)));
    // Quantised to the encoder's 0.01°.
    CHECK(std::abs(std::remainder(rad_to_deg(r.angle_rad[a]), 0.01)) < 1e-6);
  }
  CHECK(peak_speed <= sim.controller().limits()[2].velocity_rad_s * 1.15);
  CHECK(peak_speed > 0.0);
  CHECK(r.angle_rad[0] == Approx(deg_to_rad(90.0)));
}

TEST_CASE("In velocity mode each axis runs at its velocity at once and stops at the end of its range") {
  PoseController pc(sdh2_axis_limits(), kStart);
  pc.set_mode(ControlMode::velocity);
  std::array<double, kAxes> velocities{};
  velocities[2] = deg_to_rad(40.0);
  velocities[3] = deg_to_rad(-20.0);
  pc.set_target_velocities(velocities);
  pc.advance(0.001);
  CHECK(pc.reference_velocity_rad_s(2) == Approx(deg_to_rad(40.0)));
  CHECK(pc.state(2) == AxisState::speed_mode);
  CHECK(pc.state(1) == AxisState::idle);
  for (int i = 0; i < 499; ++i) pc.advance(0.001);
  CHECK(rad_to_deg(pc.reference_rad(2)) == Approx(20.0).margin(0.01));
  CHECK(rad_to_deg(pc.reference_rad(3)) == Approx(-10.0).margin(0.01));
  CHECK(pc.reference_rad(1) == 0.0);
  // 90° is reached after 2.25 s: the axis stops there.
  for (int i = 0; i < 2000; ++i) pc.advance(0.001);
  CHECK(rad_to_deg(pc.reference_rad(2)) == Approx(90.0));
  CHECK(pc.reference_velocity_rad_s(2) == 0.0);
  CHECK(pc.state(2) == AxisState::limits_reached);
  // A move started with `m` does nothing here.
  pc.set_targets(kTarget);
  CHECK(pc.start_move() == 0.0);
}

TEST_CASE("In velocity mode with ramps an axis reaches its velocity and rest at its acceleration") {
  PoseController pc(sdh2_axis_limits(), kStart);
  pc.set_mode(ControlMode::velocity_ramp);
  std::array<double, kAxes> accelerations{};
  accelerations.fill(deg_to_rad(100.0));
  accelerations[2] = deg_to_rad(20.0);
  pc.set_accelerations(accelerations);
  std::array<double, kAxes> velocities{};
  velocities[2] = deg_to_rad(-20.0);
  pc.set_target_velocities(velocities);
  for (int i = 0; i < 500; ++i) pc.advance(0.001);  // 0.5 s at 20 °/s²: 10 °/s, 2.5° covered
  CHECK(rad_to_deg(pc.reference_velocity_rad_s(2)) == Approx(-10.0).margin(0.05));
  CHECK(rad_to_deg(pc.reference_rad(2)) == Approx(-2.5).margin(0.05));
  CHECK(pc.state(2) == AxisState::speed_mode);
  for (int i = 0; i < 1500; ++i) pc.advance(0.001);  // at 20 °/s from 1 s on: -10° then -30°
  CHECK(rad_to_deg(pc.reference_velocity_rad_s(2)) == Approx(-20.0));
  CHECK(rad_to_deg(pc.reference_rad(2)) == Approx(-30.0).margin(0.05));
  velocities[2] = 0.0;
  pc.set_target_velocities(velocities);
  for (int i = 0; i < 500; ++i) pc.advance(0.001);
  CHECK(pc.state(2) == AxisState::speed_mode);  // still slowing down: 1 s from 20 °/s
  for (int i = 0; i < 510; ++i) pc.advance(0.001);
  CHECK(pc.reference_velocity_rad_s(2) == 0.0);
  CHECK(rad_to_deg(pc.reference_rad(2)) == Approx(-40.0).margin(0.05));
  CHECK(pc.state(2) == AxisState::idle);
}

TEST_CASE("A change of controller mode brings the axes to rest where they are") {
  PoseController pc(sdh2_axis_limits(), kStart);
  pc.set_targets(kTarget);
  pc.start_move();
  pc.advance(0.1);
  const double halfway = pc.reference_rad(1);
  pc.set_mode(ControlMode::velocity_ramp);
  for (int i = 0; i < 100; ++i) pc.advance(0.001);
  CHECK(pc.reference_rad(1) == halfway);
  CHECK(pc.reference_velocity_rad_s(1) == 0.0);
  CHECK(pc.state(1) == AxisState::idle);
}
