#pragma once
// The object's orientation, from the measured contacts only (no external measurement).

#include "sdh/geometry.hpp"

namespace sdh {

/// φ: the angle the contact segment P1→P2 has turned since the grasp was established,
/// positive counter-clockwise (finger 1 on the left, fingers pointing up), in (−π, π].
/// It is recomputed from the measured contacts every step rather than by summing the commanded
/// steps, because the contacts roll on the curved pads and the object lags the fingers.
class OrientationEstimator {
 public:
  /// Takes the current segment as φ = 0.
  void reset(const Vec2& p1, const Vec2& p2);
  double estimate(const Vec2& p1, const Vec2& p2) const;
  double reference_angle_rad() const { return reference_angle_rad_; }

 private:
  double reference_angle_rad_ = 0.0;
};

}  // namespace sdh
