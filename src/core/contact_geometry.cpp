// SPDX-License-Identifier: Apache-2.0
#include "sdh/contact_geometry.hpp"

#include <cmath>

namespace sdh {

PadPoint pad_point(const FingertipPadShape& pad, double along_mm) {
  if (along_mm < pad.flat_length_mm) {
    return {Vec2(pad.flat_start_x_mm + along_mm, pad.flat_y_mm), Vec2(0.0, 1.0), false};
  }
  // The arc starts where the flat part ends, directly above K, so the arc angle from K's
  // vertical is the distance travelled along the arc over its radius.
  const double arc_angle_rad = (along_mm - pad.flat_length_mm) / pad.arc_radius_mm;
  const Vec2 radial(std::sin(arc_angle_rad), std::cos(arc_angle_rad));
  return {pad.arc_center_mm + pad.arc_radius_mm * radial, radial, true};
}

VirtualLink virtual_link(const Vec2& tip_point_mm) {
  return {tip_point_mm.norm(), std::atan2(tip_point_mm.x(), tip_point_mm.y())};
}

}  // namespace sdh
