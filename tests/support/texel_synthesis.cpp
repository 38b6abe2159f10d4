// SPDX-License-Identifier: Apache-2.0
#include "texel_synthesis.hpp"

#include <algorithm>
#include <cmath>

namespace sdh::test {

void synthesize_pad(const PadLayout& layout, const TactileCalibration& calibration, const ContactBlob& blob,
                    std::span<std::uint16_t> texels, std::mt19937* rng, double noise_counts) {
  const double texel_area = layout.pitch_mm * layout.pitch_mm;
  const double newtons_per_count = calibration.pressure_n_per_mm2_per_count * texel_area;
  double weight_sum = 0.0;
  for (int row = 0; row < layout.rows; ++row)
    for (int col = 0; col < layout.cols; ++col) {
      if (!layout.has_texel(row, col)) continue;
      const double da = layout.row_center_mm(row) - blob.along_mm;
      const double dc = layout.col_center_mm(col) - blob.across_mm;
      weight_sum += std::exp(-(da * da + dc * dc) / (2 * blob.spread_mm * blob.spread_mm));
    }
  std::normal_distribution<double> noise(0.0, noise_counts);
  for (int row = 0; row < layout.rows; ++row)
    for (int col = 0; col < layout.cols; ++col) {
      std::uint16_t& texel = texels[static_cast<std::size_t>(row * layout.cols + col)];
      if (!layout.has_texel(row, col)) {
        texel = 0;
        continue;
      }
      const double da = layout.row_center_mm(row) - blob.along_mm;
      const double dc = layout.col_center_mm(col) - blob.across_mm;
      const double w = std::exp(-(da * da + dc * dc) / (2 * blob.spread_mm * blob.spread_mm));
      double counts = weight_sum > 0.0 ? blob.force_n * w / weight_sum / newtons_per_count : 0.0;
      if (rng != nullptr) counts += noise(*rng);
      texel = static_cast<std::uint16_t>(std::clamp(std::round(counts), 0.0, double(kMaxTexelValue)));
    }
}

}  // namespace sdh::test
