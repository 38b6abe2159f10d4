#include "sdh/orientation.hpp"

#include "sdh/strategy.hpp"

#include <cmath>
#include <numbers>

namespace sdh {

void OrientationEstimator::reset(const Vec2& p1, const Vec2& p2) {
  reference_angle_rad_ = segment_angle(p1, p2);
}

double OrientationEstimator::estimate(const Vec2& p1, const Vec2& p2) const {
  return std::remainder(segment_angle(p1, p2) - reference_angle_rad_, 2 * std::numbers::pi);
}

}  // namespace sdh
