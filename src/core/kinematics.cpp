// SPDX-License-Identifier: Apache-2.0
#include "sdh/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sdh {

Vec2 finger_to_world_point(const HandGeometry& hand, int finger, const Vec2& p) {
  return finger == 0 ? p : Vec2(hand.base_distance_mm - p.x(), p.y());
}

Vec2 finger_to_world_direction(int finger, const Vec2& d) { return finger == 0 ? d : Vec2(-d.x(), d.y()); }

Vec2 world_to_finger_point(const HandGeometry& hand, int finger, const Vec2& p) {
  // The mirror is its own inverse.
  return finger_to_world_point(hand, finger, p);
}

FingerPose forward_pose(const HandGeometry& hand, int finger, const FingerJoints& q) {
  const double distal_abs_rad = q.proximal_rad + q.distal_rad;
  return {
      finger_to_world_point(hand, finger, hand.proximal_link_mm * link_direction(q.proximal_rad)),
      finger_to_world_direction(finger, link_direction(distal_abs_rad)),
      finger_to_world_direction(finger, link_direction(distal_abs_rad + std::numbers::pi / 2)),
  };
}

OpposedPoses forward_poses(const HandGeometry& hand, const OpposedJoints& q) {
  return {forward_pose(hand, 0, q[0]), forward_pose(hand, 1, q[1])};
}

Vec2 tip_point_to_world(const FingerPose& pose, const Vec2& tip_point_mm) {
  return pose.distal_joint_mm + tip_direction_to_world(pose, tip_point_mm);
}

Vec2 tip_direction_to_world(const FingerPose& pose, const Vec2& tip_direction) {
  return tip_direction.x() * pose.tip_x_axis + tip_direction.y() * pose.tip_y_axis;
}

Vec2 forward_contact(const HandGeometry& hand, int finger, const FingerJoints& q, const VirtualLink& link) {
  const Vec2 tip_point = link.length_mm * Vec2(std::sin(link.angle_rad), std::cos(link.angle_rad));
  return tip_point_to_world(forward_pose(hand, finger, q), tip_point);
}

bool within_joint_limits(const HandGeometry& hand, const FingerJoints& q) {
  const auto inside = [&](double a) { return a >= hand.joint_min_rad && a <= hand.joint_max_rad; };
  return inside(q.proximal_rad) && inside(q.distal_rad);
}

IkSolution inverse_contact(const HandGeometry& hand, int finger, const Vec2& target_mm, const VirtualLink& link) {
  const Vec2 target = world_to_finger_point(hand, finger, target_mm);
  const double l1 = hand.proximal_link_mm;
  const double r = link.length_mm;
  const double psi = std::numbers::pi / 2 - link.angle_rad;

  // Cosine law in the triangle (base, distal joint, contact): the elbow angle e = θd + ψ.
  double cos_elbow = (target.squaredNorm() - l1 * l1 - r * r) / (2.0 * l1 * r);
  constexpr double kRounding = 1e-12;  // a target exactly on the workspace boundary
  if (std::abs(cos_elbow) > 1.0 + kRounding) return {IkStatus::out_of_reach, {}};
  cos_elbow = std::clamp(cos_elbow, -1.0, 1.0);
  const double elbow = std::acos(cos_elbow);  // ≥ 0: the opposed branch

  const double target_angle = std::atan2(target.x(), target.y());
  const double offset = std::atan2(r * std::sin(elbow), l1 + r * cos_elbow);
  const FingerJoints q{std::remainder(target_angle - offset, 2 * std::numbers::pi), elbow - psi};
  return {within_joint_limits(hand, q) ? IkStatus::ok : IkStatus::joint_limit, q};
}

}  // namespace sdh
