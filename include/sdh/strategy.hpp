// SPDX-License-Identifier: Apache-2.0
#pragma once
// Paper eqs (15)–(24): the grasp force, the distance between the contacts, and where the
// contacts should be after the next manipulation step.

#include "sdh/geometry.hpp"

#include <array>

namespace sdh {

/// Eq (15): the grasp force is the mean of the two fingertip forces.
inline double grasp_force(double force_1_n, double force_2_n) { return 0.5 * (force_1_n + force_2_n); }

struct ForceBand {
  double min_n;    ///< F_min
  double max_n;    ///< F_max
  double step_mm;  ///< λ: how far the distance shrinks at or below F_min
  /// How far it grows at or above F_max: a fraction of λ, because releasing is the direction that
  /// drops the object. Near a pad's joint end the grip is stiff (about 3 N per mm on the
  /// emulator), and a whole λ there took a grasp from just above F_max to well below F_min.
  double release_step_mm = 0.25;
};

/// Eq (17) with its sign corrected: d is the distance between the contacts, so a force at or
/// below F_min must shrink it (−λ) and one at or above F_max must grow it (+release_step_mm).
double distance_change(const ForceBand& band, double grasp_force_n);

/// Angle of the segment P1→P2 in Σ_O, measured from x towards z (counter-clockwise as seen with
/// finger 1 on the left and the fingers pointing up).
double segment_angle(const Vec2& p1, const Vec2& p2);

/// Where the two contacts should go next (eqs (19)–(24)): on a circle about the midpoint C of
/// P1 and P2 whose diameter is the next distance, with the segment turned by `turn_rad`.
/// The paper writes the segment's angle as the object orientation φ, which is only true when the
/// grasp started with a horizontal segment; here the measured segment angle is used.
std::array<Vec2, 2> next_contact_points(const Vec2& p1, const Vec2& p2, double next_distance_mm, double turn_rad);

}  // namespace sdh
