// SPDX-License-Identifier: Apache-2.0
#pragma once
// The MuJoCo model (MJCF text) of the two opposed fingers and the scenario's object.
//
// World frame = Σ_O in metres: x from finger 0's base joint towards finger 2's, z up, y across
// the pads; gravity along −z. Finger 0's hinges turn about +y, so a positive angle bends the
// link from +z towards +x (inwards), the firmware's sign. Finger 2 (planar finger 1) is the same
// chain turned 180° about z at x = 66 mm, which mirrors it without a left-handed frame.
// The object has three joints: slide x, slide z and a hinge about −y, so its angle is
// counter-clockwise positive as seen with finger 0 on the left (the project's φ).

#include "sdh/geometry.hpp"
#include "sdh/sim/pad_frame.hpp"
#include "sdh/sim/scenario.hpp"

#include <string>

namespace sdh::sim {

/// Physical parameters of the model that no data sheet gives, each with the reason for its value.
struct ModelTuning {
  double timestep_s = 0.001;
  /// Contact softness (MuJoCo solref/solimp): a 4 ms, critically damped contact at 1 kHz
  /// (solref's time constant must stay above two timesteps), stiff enough that 2 N press the
  /// pad less than 0.1 mm.
  double contact_timeconst_s = 0.004;
  double contact_dampratio = 1.0;
  /// Elliptic friction cones (the true cone, not a pyramid) with a high impratio, and the
  /// noslip pass: without it MuJoCo's soft friction lets a held 22 g block creep 0.35 mm in 10 s.
  /// At impratio 10 the wood cylinder, held by the daemon on the pads' arcs well inside the cone,
  /// still rolled down one pad and slid on the other: 2.7° and 0.8 mm in 10 s; at 100, 0.05°.
  double impratio = 100.0;
  int noslip_iterations = 20;
  int solver_iterations = 50;
  int arc_segments = 8;        ///< chords of the R60 arc
  double pad_radius_mm = 2.0;  ///< of the capsules that make the pads' collision shape
  /// Link masses (estimates; the SDH2's data sheet gives only the hand's total, 1.95 kg).
  double proximal_mass_kg = 0.10;
  double distal_mass_kg = 0.08;
  /// Reflected rotor inertia of the geared joint motors: it dominates the links' own inertia
  /// and keeps the servo loop's natural frequency well below the physics rate.
  double armature_kg_m2 = 0.002;
  ProximalPadShape proximal_pad{};
};

std::string make_mjcf(const HandGeometry& hand, const ObjectSpec& object, const ModelTuning& tuning);

/// Names of the model's elements, for the simulator to look them up.
inline constexpr const char* kObjectBody = "object";
inline constexpr const char* kObjectJoints[3] = {"object_x", "object_z", "object_angle"};
/// Finger f's joints are "f<f>_proximal" and "f<f>_distal"; its pad geoms "f<f>_proximal_pad<k>"
/// and "f<f>_distal_pad<k>"; bodies "f<f>_proximal" and "f<f>_distal".
std::string finger_name(int finger, const char* part);

}  // namespace sdh::sim
