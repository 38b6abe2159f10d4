// SPDX-License-Identifier: Apache-2.0
#pragma once
// Plants for the servers' tests: they record what the server asked of them and report fixed,
// recognisable measurements, with no physics at all.

#include "sdh/sim/joint_plant.hpp"
#include "sdh/sim/tactile_plant.hpp"

#include <array>
#include <cstdint>

namespace sim_test {

using namespace sdh::sim;

class FakeJointPlant final : public JointPlant {
 public:
  AxisValues targets_deg{};
  AxisValues velocities_deg_s{};
  AxisValues accelerations_deg_s2{};
  AxisValues current_limits_a{};
  AxisFlags powered{};
  sdh::sdh2::Controller controller = sdh::sdh2::Controller::pose;
  sdh::sdh2::VelocityProfile profile = sdh::sdh2::VelocityProfile::sin_square;
  int moves = 0;
  int stops = 0;
  double move_duration_s = 4.51;

  AxisValues actual_deg{0, -10, 10, -10, 10, -10, 10};
  AxisValues actual_velocities{1, 2, 3, 4, 5, 6, 7};
  AxisStates states{};
  Temperatures temperatures{30, 31, 32, 33, 34, 35, 36, 40, 41};

  void set_target_angles_deg(const AxisValues& angles_deg) override { targets_deg = angles_deg; }
  void set_target_velocities_deg_s(const AxisValues& v) override { velocities_deg_s = v; }
  void set_target_accelerations_deg_s2(const AxisValues& a) override { accelerations_deg_s2 = a; }
  void set_controller(sdh::sdh2::Controller c) override { controller = c; }
  void set_velocity_profile(sdh::sdh2::VelocityProfile p) override { profile = p; }
  void set_power(const AxisFlags& on) override { powered = on; }
  void set_current_limits_a(const AxisValues& limits_a) override { current_limits_a = limits_a; }
  // A move is instantaneous here: the actual angles jump to the targets.
  double start_move() override {
    ++moves;
    actual_deg = targets_deg;
    return move_duration_s;
  }
  void stop() override { ++stops; }
  AxisValues actual_angles_deg() const override { return actual_deg; }
  AxisValues actual_velocities_deg_s() const override { return actual_velocities; }
  AxisValues reference_velocities_deg_s() const override { return actual_velocities; }
  AxisStates axis_states() const override { return states; }
  Temperatures temperatures_c() const override { return temperatures; }
};

class FakeTactilePlant final : public TactilePlant {
 public:
  std::array<std::uint16_t, kTexelCount> texels{};
  std::uint32_t timestamp_ms = 0;

  std::span<const std::uint16_t, kTexelCount> latest_texels() const override { return texels; }
  std::uint32_t latest_timestamp_ms() const override { return timestamp_ms; }
};

}  // namespace sim_test
