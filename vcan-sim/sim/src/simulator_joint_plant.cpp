// SPDX-License-Identifier: Apache-2.0
#include "sdh/sim/simulator_joint_plant.hpp"

#include "sdh/geometry.hpp"

namespace sdh::sim {

namespace {

std::array<double, kAxes> to_rad(const AxisValues& deg) {
  std::array<double, kAxes> rad{};
  for (std::size_t a = 0; a < kAxisCount; ++a) rad[a] = deg_to_rad(deg[a]);
  return rad;
}

AxisValues to_deg(const std::array<double, kAxes>& rad) {
  AxisValues deg{};
  for (std::size_t a = 0; a < kAxisCount; ++a) deg[a] = rad_to_deg(rad[a]);
  return deg;
}

sdh2::AxisState firmware_state(AxisState state) {
  switch (state) {
    case AxisState::idle: return sdh2::AxisState::idle;
    case AxisState::positioning: return sdh2::AxisState::positioning;
    case AxisState::speed_mode: return sdh2::AxisState::speed_mode;
    case AxisState::limits_reached: return sdh2::AxisState::limits_reached;
  }
  return sdh2::AxisState::idle;
}

ControlMode control_mode(sdh2::Controller controller) {
  switch (controller) {
    case sdh2::Controller::pose: return ControlMode::pose;
    case sdh2::Controller::velocity: return ControlMode::velocity;
    case sdh2::Controller::velocity_acceleration: return ControlMode::velocity_ramp;
  }
  return ControlMode::pose;
}

// Warm but well below the firmware's limits: what a hand reports after some minutes of work.
constexpr double kMotorTemperature_c = 38.0;
constexpr double kControllerTemperature_c = 42.0;
constexpr double kPcbTemperature_c = 45.0;

}  // namespace

SimulatorJointPlant::SimulatorJointPlant(Simulator& simulator) : simulator_(simulator) {
  for (std::size_t a = 0; a < kAxisCount; ++a) {
    targets_deg_[a] = rad_to_deg(simulator_.controller().target_rad(static_cast<int>(a)));
    powered_[a] = true;
  }
  current_limits_a_.fill(0.5);
}

void SimulatorJointPlant::set_target_angles_deg(const AxisValues& angles_deg) {
  targets_deg_ = angles_deg;
  apply_targets();
}

void SimulatorJointPlant::set_target_velocities_deg_s(const AxisValues& velocities_deg_s) {
  velocities_deg_s_ = velocities_deg_s;
  apply_velocities();
}

void SimulatorJointPlant::set_target_accelerations_deg_s2(const AxisValues& accelerations_deg_s2) {
  simulator_.set_accelerations(to_rad(accelerations_deg_s2));
}

void SimulatorJointPlant::set_controller(sdh2::Controller controller) {
  controller_ = controller;
  simulator_.set_mode(control_mode(controller));
  apply_velocities();
}

void SimulatorJointPlant::set_velocity_profile(sdh2::VelocityProfile profile) {
  simulator_.set_profile(profile == sdh2::VelocityProfile::ramp ? VelocityProfile::ramp : VelocityProfile::sin_squared);
}

void SimulatorJointPlant::set_power(const AxisFlags& powered) {
  // An axis powered on holds where it went while limp, not where its reference was left; one
  // powered off stops at once, whatever it was doing.
  for (std::size_t a = 0; a < kAxisCount; ++a) {
    if (powered[a] && !powered_[a]) simulator_.hold_where_it_is(static_cast<int>(a));
    if (!powered[a] && powered_[a]) simulator_.halt(static_cast<int>(a));
  }
  powered_ = powered;
  std::array<bool, kAxes> on{};
  for (std::size_t a = 0; a < kAxisCount; ++a) on[a] = powered_[a];
  simulator_.set_powered(on);
  apply_current_limits();
  apply_targets();
  apply_velocities();
}

void SimulatorJointPlant::set_current_limits_a(const AxisValues& limits_a) {
  current_limits_a_ = limits_a;
  apply_current_limits();
}

double SimulatorJointPlant::start_move() {
  // An axis switched off since the targets were set must not be dragged along.
  apply_targets();
  return simulator_.start_move();
}

void SimulatorJointPlant::stop() { simulator_.stop(); }

AxisValues SimulatorJointPlant::actual_angles_deg() const { return to_deg(simulator_.joint_readings().angle_rad); }

AxisValues SimulatorJointPlant::actual_velocities_deg_s() const {
  return to_deg(simulator_.joint_readings().velocity_rad_s);
}

AxisValues SimulatorJointPlant::reference_velocities_deg_s() const {
  AxisValues deg_s{};
  for (std::size_t a = 0; a < kAxisCount; ++a) {
    deg_s[a] = rad_to_deg(simulator_.controller().reference_velocity_rad_s(static_cast<int>(a)));
  }
  return deg_s;
}

AxisStates SimulatorJointPlant::axis_states() const {
  AxisStates states{};
  for (std::size_t a = 0; a < kAxisCount; ++a) {
    states[a] =
        powered_[a] ? firmware_state(simulator_.controller().state(static_cast<int>(a))) : sdh2::AxisState::disabled;
  }
  return states;
}

Temperatures SimulatorJointPlant::temperatures_c() const {
  Temperatures temperatures{};
  for (std::size_t a = 0; a < kAxisCount; ++a) temperatures[a] = kMotorTemperature_c;
  temperatures[kAxisCount] = kControllerTemperature_c;
  temperatures[kAxisCount + 1] = kPcbTemperature_c;
  return temperatures;
}

void SimulatorJointPlant::apply_current_limits() {
  std::array<double, kAxes> amps{};
  for (std::size_t a = 0; a < kAxisCount; ++a) amps[a] = powered_[a] ? current_limits_a_[a] : 0.0;
  simulator_.set_current_limits(amps);
}

void SimulatorJointPlant::apply_velocities() {
  if (controller_ == sdh2::Controller::pose) {
    // The velocities of the next coordinated move.
    simulator_.set_velocities(to_rad(velocities_deg_s_));
    return;
  }
  std::array<double, kAxes> rad_s = to_rad(velocities_deg_s_);
  for (std::size_t a = 0; a < kAxisCount; ++a) {
    if (!powered_[a]) rad_s[a] = 0.0;  // the velocity modes do not enable axes: `power` does
  }
  simulator_.set_target_velocities(rad_s);
}

void SimulatorJointPlant::apply_targets() {
  std::array<double, kAxes> rad = to_rad(targets_deg_);
  for (std::size_t a = 0; a < kAxisCount; ++a) {
    if (!powered_[a]) rad[a] = simulator_.controller().reference_rad(static_cast<int>(a));
  }
  simulator_.set_targets(rad);
}

}  // namespace sdh::sim
