// SPDX-License-Identifier: Apache-2.0
#pragma once
// The object's orientation, from joint angles and tactile contacts only (no external measurement).

#include "sdh/geometry.hpp"
#include "sdh/kinematics.hpp"

#include <array>

namespace sdh {

/// φ: how far the object has turned since the grasp was established, positive counter-clockwise
/// (finger 1 on the left, fingers pointing up).
///
/// The paper takes φ as the turn of the segment between the two contact points. That segment
/// also turns when the contacts roll: the curved pads roll on the object whenever a fingertip
/// turns relative to it, and a two-joint finger cannot keep its tip's orientation while it
/// places its contact point. On the emulator the contact segment ran the opposite way to the
/// object (−8° while the object turned +8°). So φ is integrated instead from how the fingertips
/// move at the contacts: as long as nothing slips (which the friction check is for), the object's
/// material points under the pads move with the pads' material points, so the object turns by
/// the angle the segment between those two material points turns, whatever its shape. Each
/// update takes the pad points in contact now, and the fingertip poses of the last update and of
/// this one; reading noise telescopes away, it does not add up.
///
/// The paper's φ is kept as contact_segment_rad(), for comparison.
///
/// It takes the fingertips' poses, not the joints: the core has them for the measured joints
/// already, and the last update's are kept, so no pose is computed twice.
class OrientationEstimator {
 public:
  /// Takes the current configuration as φ = 0. `pad_mm`: each pad's contact point in Σt.
  void reset(const OpposedPoses& poses, const std::array<Vec2, kFingers>& pad_mm);
  /// Adds the turn of the material points at `pad_mm` from the last update's poses to `poses`.
  void update(const OpposedPoses& poses, const std::array<Vec2, kFingers>& pad_mm);
  /// The fingers moved without both pads on the object: that motion did not turn it.
  void skip(const OpposedPoses& poses) { poses_ = poses; }

  double orientation_rad() const { return orientation_rad_; }
  /// The paper's estimate at the last update: the turn of the contact segment since reset, in (−π, π].
  double contact_segment_rad() const { return contact_segment_rad_; }

 private:
  OpposedPoses poses_{};
  double orientation_rad_ = 0.0;
  double reference_segment_rad_ = 0.0;
  double contact_segment_rad_ = 0.0;
};

}  // namespace sdh
