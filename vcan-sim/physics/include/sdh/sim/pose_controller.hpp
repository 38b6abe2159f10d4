// SPDX-License-Identifier: Apache-2.0
#pragma once
// The SDH2 firmware's axis controllers as the host sees them. In pose mode: per-axis targets,
// and a move command that starts a coordinated move so that every axis arrives at the same
// time, each within its velocity and acceleration limits, with a sin² or ramp (trapezoid)
// velocity profile. In the velocity modes: each axis runs at its target velocity, taken at once
// or reached at the axis' acceleration, and stops at the ends of its range.
// This produces the reference the servo follows; the servo itself is in the simulator.

#include <array>
#include <cstdint>

namespace sdh::sim {

constexpr int kAxes = 7;

/// The firmware's axis state codes that the emulator produces.
enum class AxisState : std::uint8_t { idle = 0, positioning = 1, speed_mode = 2, limits_reached = 7 };
/// What the firmware's `con` selects: coordinated pose moves started with `m`, or each axis at
/// a velocity of its own, taken at once or reached along an acceleration ramp (firmware 0.0.2.6
/// and later).
enum class ControlMode : std::uint8_t { pose = 0, velocity = 1, velocity_ramp = 2 };
enum class VelocityProfile : std::uint8_t { sin_squared = 0, ramp = 1 };

struct AxisLimits {
  double min_rad;
  double max_rad;
  double velocity_rad_s;
  double acceleration_rad_s2;
};

/// Limits of the SDH2's axes: angle ranges and acceleration limits from the firmware (older
/// firmware's acceleration table), velocity limits within the range `vlim` reports.
std::array<AxisLimits, kAxes> sdh2_axis_limits();

class PoseController {
 public:
  PoseController(const std::array<AxisLimits, kAxes>& limits, const std::array<double, kAxes>& start_rad);

  /// Targets are clamped to the axis limits, as the firmware does.
  void set_targets(const std::array<double, kAxes>& targets_rad);
  void set_profile(VelocityProfile profile) { profile_ = profile; }
  /// A change of mode brings every axis to rest where it is: no move and no velocity carry over.
  void set_mode(ControlMode mode);
  ControlMode mode() const { return mode_; }
  /// Velocity modes: the signed velocity each axis is to run at (the firmware's `v` there). In
  /// velocity_ramp mode the accelerations of set_accelerations() are the ramps'. Kept but
  /// unused in pose mode.
  void set_target_velocities(const std::array<double, kAxes>& velocities_rad_s) {
    target_vel_rad_s_ = velocities_rad_s;
  }
  double target_velocity_rad_s(int axis) const { return target_vel_rad_s_[axis]; }
  /// The velocities and accelerations moves may use (the firmware's `v` and `a`), from the next
  /// start_move() on. Zero or negative values are ignored: such an axis could never arrive.
  void set_velocities(const std::array<double, kAxes>& velocities_rad_s);
  void set_accelerations(const std::array<double, kAxes>& accelerations_rad_s2);
  /// Starts the coordinated move from the current reference to the targets; returns its duration.
  /// Outside pose mode it starts nothing and returns 0.
  double start_move();
  /// Ends the move where the reference is now.
  void stop();
  /// The axis' reference starts afresh at `rad`, at rest, with `rad` as its target and no
  /// velocity to run at: an axis powered on holds where it is rather than where its reference
  /// was left when it went limp, and one powered off stops where it is.
  void hold_at(int axis, double rad);
  void advance(double dt_s);

  double reference_rad(int axis) const { return ref_rad_[axis]; }
  double reference_velocity_rad_s(int axis) const { return ref_vel_rad_s_[axis]; }
  AxisState state(int axis) const { return state_[axis]; }
  double target_rad(int axis) const { return target_rad_[axis]; }
  double move_duration_s() const { return duration_s_; }
  const std::array<AxisLimits, kAxes>& limits() const { return limits_; }

 private:
  /// The shortest time in which `axis` covers `distance_rad` with its limits and the profile.
  double min_duration_s(int axis, double distance_rad) const;
  /// Fraction of the distance covered and its rate, at time t of a move of duration T.
  void sample(int axis, double t_s, double& fraction, double& rate_per_s) const;
  void advance_velocities(double dt_s);

  std::array<AxisLimits, kAxes> limits_;
  std::array<double, kAxes> target_rad_{};
  std::array<double, kAxes> ref_rad_{};
  std::array<double, kAxes> ref_vel_rad_s_{};
  std::array<double, kAxes> start_rad_{};
  std::array<double, kAxes> ramp_accel_rad_s2_{};  ///< ramp profile: per-axis acceleration
  std::array<double, kAxes> target_vel_rad_s_{};
  std::array<AxisState, kAxes> state_{};
  VelocityProfile profile_ = VelocityProfile::sin_squared;
  ControlMode mode_ = ControlMode::pose;
  double duration_s_ = 0.0;
  double elapsed_s_ = 0.0;
  bool moving_ = false;
};

}  // namespace sdh::sim
