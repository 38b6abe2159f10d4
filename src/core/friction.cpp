// SPDX-License-Identifier: Apache-2.0
#include "sdh/friction.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sdh {

namespace {
double angle_between(const Vec2& a, const Vec2& b) {
  // atan2 of cross and dot stays accurate near 0 and π, where acos of the dot does not.
  return std::atan2(std::abs(a.x() * b.y() - a.y() * b.x()), a.dot(b));
}
}  // namespace

FrictionCheck check_friction(const std::array<Vec2, 2>& contact, const std::array<Vec2, 2>& normal,
                             double friction_coefficient) {
  FrictionCheck check;
  check.cone_half_angle_rad = std::atan(friction_coefficient);
  const Vec2 segment = contact[1] - contact[0];
  check.normal_angle_rad[0] = angle_between(normal[0], segment);
  check.normal_angle_rad[1] = angle_between(normal[1], -segment);
  check.holds = segment.squaredNorm() > 0.0 && check.normal_angle_rad[0] < check.cone_half_angle_rad &&
                check.normal_angle_rad[1] < check.cone_half_angle_rad;
  return check;
}

double flat_contact_omega(const VirtualLink& link, double distal_joint_to_other_contact_mm,
                          double contact_distance_mm) {
  const double r = link.length_mm;
  const double cos_at_contact = (-distal_joint_to_other_contact_mm * distal_joint_to_other_contact_mm + r * r +
                                 contact_distance_mm * contact_distance_mm) /
                                (2.0 * r * contact_distance_mm);
  return std::acos(std::clamp(cos_at_contact, -1.0, 1.0)) - std::numbers::pi / 2 + link.angle_rad;
}

}  // namespace sdh
