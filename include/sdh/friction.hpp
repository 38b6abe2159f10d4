// SPDX-License-Identifier: Apache-2.0
#pragma once
// S_G: whether two frictional contacts hold the object (force closure in the plane).

#include "sdh/contact_geometry.hpp"
#include "sdh/geometry.hpp"

#include <array>

namespace sdh {

struct FrictionCheck {
  bool holds = false;  ///< S_G
  /// β_i: angle between contact i's surface normal (into the object) and the segment from
  /// contact i to the other contact. Holds when both are below α = atan μ.
  std::array<double, 2> normal_angle_rad{};
  double cone_half_angle_rad = 0.0;  ///< α
};

/// Vector form, valid on the flat part and the arc alike: `normal[i]` is the unit inward
/// normal at `contact[i]`, both in Σ_O.
FrictionCheck check_friction(const std::array<Vec2, 2>& contact, const std::array<Vec2, 2>& normal,
                             double friction_coefficient);

/// Paper eqs (26)/(27) for a contact on the flat part, written in the fingertip frame: ω is the
/// angle at P_i between the flat pad's tangent (pointing back to the joint) and P_i→P_j, from
/// the triangle (C_i, P_i, P_j). The printed equations also subtract the distal joint angle,
/// which cannot appear: the triangle and the pad both live in Σt. Eq (25): the contact holds
/// when π/2 − α < ω < π/2 + α. Used to cross-check check_friction().
double flat_contact_omega(const VirtualLink& link, double distal_joint_to_other_contact_mm, double contact_distance_mm);

}  // namespace sdh
