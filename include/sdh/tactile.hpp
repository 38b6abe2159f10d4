// SPDX-License-Identifier: Apache-2.0
#pragma once
// One tactile pad's texel matrix to one contact: which texels touch, how hard, and where.

#include "sdh/geometry.hpp"

#include <cstdint>
#include <span>

namespace sdh {

/// Texel values are 12-bit; anything larger did not come from a DSA matrix.
constexpr std::uint16_t kMaxTexelValue = 4095;

struct TactileCalibration {
  /// Linear calibration: pressure on a texel = value · this. The default makes a full-scale
  /// texel (4095) carry 3.6 N over its 3.4 mm × 3.4 mm, the paper's "0 to 3.6 N" range.
  double pressure_n_per_mm2_per_count = 3.6 / (4095.0 * 3.4 * 3.4);
  /// Texels at or below this value are noise. Unloaded pads read 30–50 counts at sensitivity
  /// 1.0 and rise with temperature, so the default sits well above that.
  std::uint16_t contact_threshold = 80;
  /// Values at or above this are saturated: the real pads stop responding near 3500.
  std::uint16_t saturation_value = 3500;
  /// A contact needs at least this much total normal force, so that one texel just over the
  /// threshold (0.07 N at 80 counts) is not yet a contact.
  double min_contact_force_n = 0.1;
};

/// What one pad feels.
struct Contact {
  bool present = false;    ///< false: "no contact" and the fields below are zero
  double force_n = 0.0;    ///< total normal force: Σ pressure · texel area over contacted texels
  double along_mm = 0.0;   ///< barycenter along the surface from the joint end (the paper's c_x)
  double across_mm = 0.0;  ///< barycenter across the pad from its centre line (c_y)
  double area_mm2 = 0.0;   ///< contacted texels · texel area
  int texels = 0;          ///< contacted texels
  int saturated = 0;       ///< contacted texels at or above the saturation value
  int invalid = 0;         ///< texels above 12 bits or outside the pad's shape but non-zero
};

/// Reduces a pad's texels (index = row·cols + col, `layout.texel_count()` of them) to a contact.
/// Texels that are out of range or outside the pad's shape are ignored and counted in `invalid`.
/// A span of the wrong length gives no contact and `invalid` = its length.
Contact process_pad(const PadLayout& layout, const TactileCalibration& calibration,
                    std::span<const std::uint16_t> texels);

}  // namespace sdh
