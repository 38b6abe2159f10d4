// SPDX-License-Identifier: Apache-2.0
#pragma once
// What the SDH2 firmware server needs from the emulated hand's joints: the seven axes as the
// firmware sees them, angles in degrees at this boundary (the firmware's convention: 0° straight
// up, positive bending inwards). The physics implements it; the server owns the protocol and the
// limits, so a plant never sees a target outside p_min/p_max, vlim or alim.

#include "sdh/link/sdh2_commands.hpp"

#include <array>

namespace sdh::sim {

constexpr std::size_t kAxisCount = sdh2::kAxisCount;
/// One value per axis, in the unit its name says.
using AxisValues = std::array<double, kAxisCount>;
using AxisStates = std::array<sdh2::AxisState, kAxisCount>;
using AxisFlags = std::array<bool, kAxisCount>;
/// `temp` reports the 7 axes, then the controller and the PCB.
constexpr std::size_t kTemperatureCount = kAxisCount + 2;
using Temperatures = std::array<double, kTemperatureCount>;

class JointPlant {
 public:
  virtual ~JointPlant() = default;

  // Setpoints. They take effect as the selected controller says: in pose mode the angles only
  // when start_move() is called; in the velocity modes the velocities at once.
  virtual void set_target_angles_deg(const AxisValues& angles_deg) = 0;
  virtual void set_target_velocities_deg_s(const AxisValues& velocities_deg_s) = 0;
  virtual void set_target_accelerations_deg_s2(const AxisValues& accelerations_deg_s2) = 0;
  virtual void set_controller(sdh2::Controller controller) = 0;
  virtual void set_velocity_profile(sdh2::VelocityProfile profile) = 0;
  /// Axes powered off go limp (state disabled) and ignore their targets.
  virtual void set_power(const AxisFlags& powered) = 0;
  /// Motor current limits, 0–1 A: what the motor may apply, hence the force at a contact.
  virtual void set_current_limits_a(const AxisValues& limits_a) = 0;

  /// Starts the coordinated move to the target angles (pose mode); returns how long it will take
  /// in seconds: the firmware answers `m` with this before the move has begun.
  virtual double start_move() = 0;
  /// Brings every axis to rest where it is.
  virtual void stop() = 0;

  // Measurements.
  virtual AxisValues actual_angles_deg() const = 0;
  virtual AxisValues actual_velocities_deg_s() const = 0;
  /// The ramp controller's reference velocities (`rvel`).
  virtual AxisValues reference_velocities_deg_s() const = 0;
  virtual AxisStates axis_states() const = 0;
  virtual Temperatures temperatures_c() const = 0;
};

}  // namespace sdh::sim
