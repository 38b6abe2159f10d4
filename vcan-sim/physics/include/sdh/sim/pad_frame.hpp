// SPDX-License-Identifier: Apache-2.0
#pragma once
// Where the pads are on the links, in the links' MuJoCo body frames, and how a point on a pad
// maps to the DSACON32m's along/across coordinates. Shared by the MJCF generator (which builds
// the pads' collision shapes) and the tactile synthesis (which reads contacts back), so the
// two cannot disagree.
//
// Body frames: origin on the link's joint, z along the link towards its end, x towards the pad
// (inwards, towards the other finger), y across the pad. The distal body frame is Σt with
// (x_t, y_t) = (z_body, x_body).

#include "sdh/geometry.hpp"

#include <vector>

namespace sdh::sim {

/// The proximal pad is flat on the inner face of the proximal link. HandGeometry does not
/// describe it; these are estimates from Schunk's drawings' proportions (14 rows of 3.4 mm).
struct ProximalPadShape {
  double surface_x_mm = 12.0;  ///< height of the sensing surface above the link axis
  double start_z_mm = 24.0;    ///< joint end of the sensing surface, along the link
  double length_mm = kProximalRows * 3.4;
};

/// One capsule of a pad's collision shape, in its body frame (x, z): its axis runs parallel to
/// the pad surface, `radius_mm` beneath it. A chain of capsules follows the profile without the
/// coincident box corners that make MuJoCo's box–box test report spurious deep contacts.
struct PadSegment {
  double x0_mm;
  double z0_mm;
  double x1_mm;
  double z1_mm;
};

/// The fingertip pad's flat part and its R60 arc approximated by `arc_segments` chords.
std::vector<PadSegment> distal_pad_segments(const FingertipPadShape& pad, int arc_segments, double radius_mm);
std::vector<PadSegment> proximal_pad_segments(const ProximalPadShape& pad, double radius_mm);

/// Distance along the fingertip pad's surface, from its joint end, of the surface point
/// nearest to `body_point` (x, z in the distal body frame) — the paper's c_x.
double distal_along_mm(const FingertipPadShape& pad, double x_mm, double z_mm);
/// The same for the proximal pad (x is ignored: the pad is flat).
double proximal_along_mm(const ProximalPadShape& pad, double z_mm);

}  // namespace sdh::sim
