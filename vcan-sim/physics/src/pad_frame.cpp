// SPDX-License-Identifier: Apache-2.0
#include "sdh/sim/pad_frame.hpp"

#include <cmath>

namespace sdh::sim {

std::vector<PadSegment> distal_pad_segments(const FingertipPadShape& pad, int arc_segments, double radius_mm) {
  std::vector<PadSegment> segments;
  // Σt point (x_t, y_t) is body (x = y_t, z = x_t). Flat part: Σt y = flat_y, normal +y_t.
  const double flat_x = pad.flat_y_mm - radius_mm;
  segments.push_back({flat_x, pad.flat_start_x_mm, flat_x, pad.flat_start_x_mm + pad.flat_length_mm});
  // Arc: chords of equal arc length, radius_mm inside it. A chord sags inside the arc by
  // R(1 − cos(δ/2)), 0.03 mm with 8 segments, far below a texel.
  const double total_rad = pad.arc_length_mm / pad.arc_radius_mm;
  const double r = pad.arc_radius_mm - radius_mm;
  const auto point = [&](int i, double& x, double& z) {
    const double a = total_rad * i / arc_segments;  // from K's vertical in Σt, towards the tip
    x = pad.arc_center_mm.y() + r * std::cos(a);
    z = pad.arc_center_mm.x() + r * std::sin(a);
  };
  for (int i = 0; i < arc_segments; ++i) {
    PadSegment s{};
    point(i, s.x0_mm, s.z0_mm);
    point(i + 1, s.x1_mm, s.z1_mm);
    segments.push_back(s);
  }
  return segments;
}

std::vector<PadSegment> proximal_pad_segments(const ProximalPadShape& pad, double radius_mm) {
  const double x = pad.surface_x_mm - radius_mm;
  return {{x, pad.start_z_mm, x, pad.start_z_mm + pad.length_mm}};
}

double distal_along_mm(const FingertipPadShape& pad, double x_mm, double z_mm) {
  const double arc_start_x = pad.flat_start_x_mm + pad.flat_length_mm;
  if (z_mm <= arc_start_x) return z_mm - pad.flat_start_x_mm;
  const double angle_rad = std::atan2(z_mm - pad.arc_center_mm.x(), x_mm - pad.arc_center_mm.y());
  return pad.flat_length_mm + pad.arc_radius_mm * angle_rad;
}

double proximal_along_mm(const ProximalPadShape& pad, double z_mm) { return z_mm - pad.start_z_mm; }

}  // namespace sdh::sim
