// SPDX-License-Identifier: Apache-2.0
#pragma once
// Paper eqs (1)–(4): where on the fingertip a contact is, given its barycenter along the pad.

#include "sdh/geometry.hpp"

namespace sdh {

/// A point of the fingertip pad's surface, in Σt.
struct PadPoint {
  Vec2 position_mm;  ///< P'
  Vec2 normal;       ///< unit surface normal pointing out of the pad, into the grasped object
  bool on_arc;       ///< false on the flat part
};

/// The contact point for a barycenter `along_mm` (c_x) measured along the pad surface from its
/// joint end. On the flat part the point moves along Σt's x axis; past it, along the R60 arc,
/// where the normal is radial from K (eq (1) and (2); eq (2)'s root is the arc's cosine).
PadPoint pad_point(const FingertipPadShape& pad, double along_mm);

/// The paper's virtual link from the distal joint to the contact point (eqs (3) and (4)).
struct VirtualLink {
  double length_mm;  ///< r = |P'|
  double angle_rad;  ///< φ: angle from Σt's y axis to P', positive towards the tip (x axis)
};

VirtualLink virtual_link(const Vec2& tip_point_mm);

}  // namespace sdh
