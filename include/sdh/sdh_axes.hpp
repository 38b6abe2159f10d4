// SPDX-License-Identifier: Apache-2.0
#pragma once
// The SDH2's seven axes (firmware degrees) and the planar model of the two opposed fingers.
//
// Axis 0 at 90° turns fingers 0 and 2 to face each other; the planar model needs nothing else
// from it. SDH2 finger 0 (axes 1 proximal, 2 distal) is the paper's finger 1 at x = 0 of Σ_O;
// SDH2 finger 2 (axes 5, 6) is the paper's finger 2 at x = 66 mm, as the paper's θ1, θ2 / θ5, θ6
// suggest. The firmware bends every finger axis inwards for positive angles and 0° is straight
// up, which is the planar model's convention: an axis angle is the model's angle in degrees,
// with no offsets and no sign changes. Seen with finger 0 on the left (from the side opposite
// the thumb), the object's orientation is positive counter-clockwise.

#include "sdh/kinematics.hpp"

#include <array>

namespace sdh {

constexpr int kSdhAxes = 7;
using SdhAxesDeg = std::array<double, kSdhAxes>;

/// The SDH2 axes of each modelled finger: {proximal, distal}.
constexpr std::array<std::array<int, 2>, kFingers> kFingerAxes{{{1, 2}, {5, 6}}};
constexpr int kBaseRotationAxis = 0;
constexpr double kOpposedBaseRotationDeg = 90.0;

OpposedJoints planar_from_axes_deg(const SdhAxesDeg& axes_deg);

/// Writes the four modelled axes of `axes_deg` and leaves the other three as they are (the
/// firmware zeroes axes a partial binary write leaves out, so callers write all seven).
void axes_deg_from_planar(const OpposedJoints& joints, SdhAxesDeg& axes_deg);

}  // namespace sdh
