// SPDX-License-Identifier: Apache-2.0
#include "sdh/tactile.hpp"

namespace sdh {

Contact process_pad(const PadLayout& layout, const TactileCalibration& calibration,
                    std::span<const std::uint16_t> texels) {
  Contact contact;
  if (texels.size() != static_cast<std::size_t>(layout.texel_count())) {
    contact.invalid = static_cast<int>(texels.size());
    return contact;
  }

  const double texel_area_mm2 = layout.pitch_mm * layout.pitch_mm;
  double value_sum = 0.0;
  double along_weighted = 0.0;
  double across_weighted = 0.0;
  // The mask and the row's centre once a row, not once a texel: this loop is the larger part of a
  // tick with a frame.
  for (int row = 0; row < layout.rows; ++row) {
    const PadLayout::Columns existing = layout.texel_columns(row);
    const double row_center_mm = layout.row_center_mm(row);
    const std::uint16_t* row_texels = texels.data() + static_cast<std::size_t>(row * layout.cols);
    for (int col = 0; col < layout.cols; ++col) {
      const std::uint16_t value = row_texels[col];
      const bool exists = col >= existing.first && col < existing.end;
      if (value > kMaxTexelValue || (!exists && value != 0)) {
        ++contact.invalid;
        continue;
      }
      if (value <= calibration.contact_threshold) continue;
      ++contact.texels;
      if (value >= calibration.saturation_value) ++contact.saturated;
      value_sum += value;
      along_weighted += value * row_center_mm;
      across_weighted += value * layout.col_center_mm(col);
    }
  }

  const double force_n = value_sum * calibration.pressure_n_per_mm2_per_count * texel_area_mm2;
  if (contact.texels == 0 || force_n < calibration.min_contact_force_n) {
    return Contact{.invalid = contact.invalid};
  }
  contact.present = true;
  contact.force_n = force_n;
  contact.along_mm = along_weighted / value_sum;
  contact.across_mm = across_weighted / value_sum;
  contact.area_mm2 = contact.texels * texel_area_mm2;
  return contact;
}

}  // namespace sdh
