// SPDX-License-Identifier: Apache-2.0
#include "sdh/sim/pose_controller.hpp"

#include "sdh/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sdh::sim {

std::array<AxisLimits, kAxes> sdh2_axis_limits() {
  constexpr double kAccelDeg[kAxes] = {5000, 400, 1500, 400, 1500, 400, 1500};
  std::array<AxisLimits, kAxes> l{};
  for (int a = 0; a < kAxes; ++a) {
    l[a] = {deg_to_rad(a == 0 ? 0.0 : -90.0), deg_to_rad(90.0), deg_to_rad(a == 0 ? 80.0 : 140.0),
            deg_to_rad(kAccelDeg[a])};
  }
  return l;
}

PoseController::PoseController(const std::array<AxisLimits, kAxes>& limits, const std::array<double, kAxes>& start_rad)
    : limits_(limits), target_rad_(start_rad), ref_rad_(start_rad), start_rad_(start_rad) {}

void PoseController::set_targets(const std::array<double, kAxes>& targets_rad) {
  for (int a = 0; a < kAxes; ++a) {
    target_rad_[a] = std::clamp(targets_rad[a], limits_[a].min_rad, limits_[a].max_rad);
  }
}

double PoseController::min_duration_s(int axis, double d) const {
  const double v = limits_[axis].velocity_rad_s;
  const double acc = limits_[axis].acceleration_rad_s2;
  if (profile_ == VelocityProfile::sin_squared) {
    // v(t) = (2d/T)·sin²(πt/T): peak velocity 2d/T, peak acceleration 2πd/T².
    return std::max(2.0 * d / v, std::sqrt(2.0 * std::numbers::pi * d / acc));
  }
  // Trapezoid: triangular when the velocity limit is never reached.
  return d <= v * v / acc ? 2.0 * std::sqrt(d / acc) : d / v + v / acc;
}

void PoseController::set_velocities(const std::array<double, kAxes>& velocities_rad_s) {
  for (int a = 0; a < kAxes; ++a) {
    if (velocities_rad_s[a] > 0.0) limits_[a].velocity_rad_s = velocities_rad_s[a];
  }
}

void PoseController::set_accelerations(const std::array<double, kAxes>& accelerations_rad_s2) {
  for (int a = 0; a < kAxes; ++a) {
    if (accelerations_rad_s2[a] > 0.0) limits_[a].acceleration_rad_s2 = accelerations_rad_s2[a];
  }
}

void PoseController::set_mode(ControlMode mode) {
  if (mode == mode_) return;
  mode_ = mode;
  moving_ = false;
  target_rad_ = ref_rad_;
  ref_vel_rad_s_.fill(0.0);
  target_vel_rad_s_.fill(0.0);
  state_.fill(AxisState::idle);
}

double PoseController::start_move() {
  if (mode_ != ControlMode::pose) return 0.0;
  start_rad_ = ref_rad_;
  duration_s_ = 0.0;
  for (int a = 0; a < kAxes; ++a) {
    duration_s_ = std::max(duration_s_, min_duration_s(a, std::abs(target_rad_[a] - start_rad_[a])));
  }
  for (int a = 0; a < kAxes; ++a) {
    // Ramp: every axis accelerates at its limit for as long as it needs to cover its distance
    // in the common duration T: d = v(T − v/a) gives the cruise velocity v ≤ the limit.
    const double d = std::abs(target_rad_[a] - start_rad_[a]);
    const double acc = limits_[a].acceleration_rad_s2;
    const double disc = std::max(0.0, acc * acc * duration_s_ * duration_s_ - 4.0 * acc * d);
    const double cruise = 0.5 * (acc * duration_s_ - std::sqrt(disc));
    ramp_accel_rad_s2_[a] = cruise > 0.0 ? acc : 0.0;
    state_[a] = d > 0.0 ? AxisState::positioning : AxisState::idle;
  }
  elapsed_s_ = 0.0;
  moving_ = duration_s_ > 0.0;
  return duration_s_;
}

void PoseController::stop() {
  moving_ = false;
  target_rad_ = ref_rad_;
  ref_vel_rad_s_.fill(0.0);
  target_vel_rad_s_.fill(0.0);
  state_.fill(AxisState::idle);
}

void PoseController::hold_at(int axis, double rad) {
  rad = std::clamp(rad, limits_[axis].min_rad, limits_[axis].max_rad);
  ref_rad_[axis] = rad;
  start_rad_[axis] = rad;
  target_rad_[axis] = rad;  // a move under way leaves it there
  ref_vel_rad_s_[axis] = 0.0;
  target_vel_rad_s_[axis] = 0.0;
}

void PoseController::sample(int axis, double t, double& fraction, double& rate) const {
  const double T = duration_s_;
  if (profile_ == VelocityProfile::sin_squared) {
    const double w = 2.0 * std::numbers::pi / T;
    fraction = t / T - std::sin(w * t) / (w * T);
    rate = (1.0 - std::cos(w * t)) / T;
    return;
  }
  const double d = std::abs(target_rad_[axis] - start_rad_[axis]);
  const double acc = ramp_accel_rad_s2_[axis];
  if (d <= 0.0 || acc <= 0.0) {
    fraction = t / T;
    rate = 1.0 / T;
    return;
  }
  const double disc = std::max(0.0, acc * acc * T * T - 4.0 * acc * d);
  const double v = 0.5 * (acc * T - std::sqrt(disc));
  const double ta = v / acc;
  double s = 0.0;
  double ds = 0.0;
  if (t < ta) {
    s = 0.5 * acc * t * t;
    ds = acc * t;
  } else if (t < T - ta) {
    s = 0.5 * acc * ta * ta + v * (t - ta);
    ds = v;
  } else {
    const double r = T - t;
    s = d - 0.5 * acc * r * r;
    ds = acc * r;
  }
  fraction = s / d;
  rate = ds / d;
}

void PoseController::advance_velocities(double dt_s) {
  for (int a = 0; a < kAxes; ++a) {
    const double wanted = target_vel_rad_s_[a];
    double velocity = wanted;
    if (mode_ == ControlMode::velocity_ramp) {
      const double step = limits_[a].acceleration_rad_s2 * dt_s;
      velocity = ref_vel_rad_s_[a] + std::clamp(wanted - ref_vel_rad_s_[a], -step, step);
    }
    double next = ref_rad_[a] + velocity * dt_s;
    // The ends of the range stop the axis, as the firmware's angle limits do.
    bool stopped_at_limit = false;
    if (next >= limits_[a].max_rad && velocity > 0.0) {
      next = limits_[a].max_rad;
      velocity = 0.0;
      stopped_at_limit = true;
    } else if (next <= limits_[a].min_rad && velocity < 0.0) {
      next = limits_[a].min_rad;
      velocity = 0.0;
      stopped_at_limit = true;
    }
    ref_rad_[a] = next;
    ref_vel_rad_s_[a] = velocity;
    // Busy while it runs or is still to reach its velocity: the library's WaitAxis() waits for
    // speed_mode to end, i.e. for the axis to come to rest.
    if (stopped_at_limit) {
      state_[a] = AxisState::limits_reached;
    } else {
      state_[a] = velocity != 0.0 || wanted != 0.0 ? AxisState::speed_mode : AxisState::idle;
    }
  }
  target_rad_ = ref_rad_;
}

void PoseController::advance(double dt_s) {
  if (mode_ != ControlMode::pose) return advance_velocities(dt_s);
  if (!moving_) {
    ref_vel_rad_s_.fill(0.0);
    return;
  }
  elapsed_s_ = std::min(elapsed_s_ + dt_s, duration_s_);
  for (int a = 0; a < kAxes; ++a) {
    double fraction = 0.0;
    double rate = 0.0;
    sample(a, elapsed_s_, fraction, rate);
    const double d = target_rad_[a] - start_rad_[a];
    ref_rad_[a] = start_rad_[a] + fraction * d;
    ref_vel_rad_s_[a] = rate * d;
  }
  if (elapsed_s_ >= duration_s_) {
    moving_ = false;
    ref_rad_ = target_rad_;
    ref_vel_rad_s_.fill(0.0);
    state_.fill(AxisState::idle);
  }
}

}  // namespace sdh::sim
