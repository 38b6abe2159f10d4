// SPDX-License-Identifier: Apache-2.0
#include "sdh/orientation.hpp"

#include "sdh/strategy.hpp"

#include <cmath>
#include <numbers>

namespace sdh {

namespace {

double segment_angle_rad(const OpposedPoses& poses, const std::array<Vec2, kFingers>& pad_mm) {
  return segment_angle(tip_point_to_world(poses[0], pad_mm[0]), tip_point_to_world(poses[1], pad_mm[1]));
}

}  // namespace

void OrientationEstimator::reset(const OpposedPoses& poses, const std::array<Vec2, kFingers>& pad_mm) {
  poses_ = poses;
  orientation_rad_ = 0.0;
  reference_segment_rad_ = segment_angle_rad(poses, pad_mm);
  contact_segment_rad_ = 0.0;
}

void OrientationEstimator::update(const OpposedPoses& poses, const std::array<Vec2, kFingers>& pad_mm) {
  const double segment_now_rad = segment_angle_rad(poses, pad_mm);
  const double turned = segment_now_rad - segment_angle_rad(poses_, pad_mm);
  orientation_rad_ += std::remainder(turned, 2 * std::numbers::pi);
  contact_segment_rad_ = std::remainder(segment_now_rad - reference_segment_rad_, 2 * std::numbers::pi);
  poses_ = poses;
}

}  // namespace sdh
