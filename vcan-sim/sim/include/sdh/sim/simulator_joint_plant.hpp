// SPDX-License-Identifier: Apache-2.0
#pragma once
// The SDH2 firmware server's JointPlant over the MuJoCo Simulator: degrees at the server's
// boundary, radians in the physics.
//
// What the physics supports and what it does not:
// - Controllers: the pose controller (coordinated moves started with `m`) and both velocity
//   controllers (PoseController's modes). In pose mode velocities and accelerations are the
//   limits of the next move (the firmware's `v` and `a` there; zero or negative values leave an
//   axis' limit as it was); in the velocity modes `v` is each axis' signed velocity, taken at
//   once, and `a` the ramp's acceleration. An axis powered off runs at none.
// - Both velocity profiles (sin² and ramp).
// - Power: an axis powered off gets a current limit of 0 A, so its servo applies no torque and
//   only its gearbox's friction holds the link (a push beyond it moves it); it reports
//   `disabled` and keeps its present angle as its target. Powered on again it holds where it is.
// - Temperatures are constants: the physics has no thermal model.
//
// Each measurement samples the encoders afresh (with their noise), as the firmware reads them
// for every request; the simulator is therefore held by non-const reference.

#include "sdh/sim/joint_plant.hpp"
#include "sdh/sim/simulator.hpp"

#include <cstdint>

namespace sdh::sim {

class SimulatorJointPlant final : public JointPlant {
 public:
  /// `simulator` must outlive the plant.
  explicit SimulatorJointPlant(Simulator& simulator);

  void set_target_angles_deg(const AxisValues& angles_deg) override;
  void set_target_velocities_deg_s(const AxisValues& velocities_deg_s) override;
  void set_target_accelerations_deg_s2(const AxisValues& accelerations_deg_s2) override;
  void set_controller(sdh2::Controller controller) override;
  void set_velocity_profile(sdh2::VelocityProfile profile) override;
  void set_power(const AxisFlags& powered) override;
  void set_current_limits_a(const AxisValues& limits_a) override;
  double start_move() override;
  void stop() override;

  AxisValues actual_angles_deg() const override;
  AxisValues actual_velocities_deg_s() const override;
  AxisValues reference_velocities_deg_s() const override;
  AxisStates axis_states() const override;
  Temperatures temperatures_c() const override;

 private:
  /// Hands the current limits to the physics, 0 A on axes powered off.
  void apply_current_limits();
  /// Hands the targets to the physics, the present reference on axes powered off.
  void apply_targets();
  /// Hands `v` to the physics as the controller reads it: pose moves' limits, or the velocity
  /// modes' velocities (0 on axes powered off).
  void apply_velocities();

  Simulator& simulator_;
  AxisValues targets_deg_{};
  AxisValues current_limits_a_{};
  AxisValues velocities_deg_s_{};
  AxisFlags powered_{};
  sdh2::Controller controller_ = sdh2::Controller::pose;
};

}  // namespace sdh::sim
