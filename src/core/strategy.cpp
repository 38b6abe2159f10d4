// SPDX-License-Identifier: Apache-2.0
#include "sdh/strategy.hpp"

#include <cmath>

namespace sdh {

double distance_change(const ForceBand& band, double grasp_force_n) {
  if (grasp_force_n <= band.min_n) return -band.step_mm;
  if (grasp_force_n >= band.max_n) return +band.release_step_mm;
  return 0.0;
}

double segment_angle(const Vec2& p1, const Vec2& p2) {
  const Vec2 d = p2 - p1;
  return std::atan2(d.y(), d.x());
}

std::array<Vec2, 2> next_contact_points(const Vec2& p1, const Vec2& p2, double next_distance_mm, double turn_rad) {
  const Vec2 center = 0.5 * (p1 + p2);
  const double angle = segment_angle(p1, p2) + turn_rad;
  const Vec2 half = 0.5 * next_distance_mm * Vec2(std::cos(angle), std::sin(angle));
  return {center - half, center + half};
}

}  // namespace sdh
