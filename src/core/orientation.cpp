// SPDX-License-Identifier: Apache-2.0
#include "sdh/orientation.hpp"

#include "sdh/strategy.hpp"

#include <cmath>
#include <numbers>

namespace sdh {

double OrientationEstimator::segment_angle_rad(const OpposedJoints& joints,
                                               const std::array<Vec2, kFingers>& pad_mm) const {
  const Vec2 p1 = tip_point_to_world(forward_pose(hand_, 0, joints[0]), pad_mm[0]);
  const Vec2 p2 = tip_point_to_world(forward_pose(hand_, 1, joints[1]), pad_mm[1]);
  return segment_angle(p1, p2);
}

void OrientationEstimator::reset(const OpposedJoints& joints, const std::array<Vec2, kFingers>& pad_mm) {
  joints_ = joints;
  orientation_rad_ = 0.0;
  reference_segment_rad_ = segment_angle_rad(joints, pad_mm);
}

void OrientationEstimator::update(const OpposedJoints& joints, const std::array<Vec2, kFingers>& pad_mm) {
  const double turned = segment_angle_rad(joints, pad_mm) - segment_angle_rad(joints_, pad_mm);
  orientation_rad_ += std::remainder(turned, 2 * std::numbers::pi);
  joints_ = joints;
}

double OrientationEstimator::contact_segment_rad(const OpposedJoints& joints,
                                                 const std::array<Vec2, kFingers>& pad_mm) const {
  return std::remainder(segment_angle_rad(joints, pad_mm) - reference_segment_rad_, 2 * std::numbers::pi);
}

}  // namespace sdh
