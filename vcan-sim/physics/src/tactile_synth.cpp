// SPDX-License-Identifier: Apache-2.0
#include "sdh/sim/tactile_synth.hpp"

#include <algorithm>
#include <cmath>

namespace sdh::sim {
namespace {

/// Share of a unit Gaussian (centre c, σ) between lo and hi.
double gaussian_share(double c, double sigma, double lo, double hi) {
  const double k = 1.0 / (sigma * std::sqrt(2.0));
  return 0.5 * (std::erf((hi - c) * k) - std::erf((lo - c) * k));
}

/// Column weights of a pad row whose existing columns are [first, first + n), summing to 1.
std::array<double, kPadCols> across_weights(const PadLayout& layout, double sigma, int first, int n) {
  std::array<double, kPadCols> w{};
  double sum = 0.0;
  for (int c = first; c < first + n; ++c) {
    const double centre = layout.col_center_mm(c);
    w[c] = gaussian_share(0.0, sigma, centre - 0.5 * layout.pitch_mm, centre + 0.5 * layout.pitch_mm);
    sum += w[c];
  }
  for (double& v : w) v /= sum;
  return w;
}

}  // namespace

int matrix_offset(const HandGeometry& hand, int matrix) {
  int offset = 0;
  for (int m = 0; m < matrix; ++m) offset += matrix_layout(hand, m).texel_count();
  return offset;
}

const PadLayout& matrix_layout(const HandGeometry& hand, int matrix) {
  return matrix % 2 == 0 ? hand.proximal_pad : hand.distal_pad;
}

TactileSynth::TactileSynth(const HandGeometry& hand, const TactileCalibration& calibration, const TactileConfig& config,
                           std::uint32_t seed)
    : hand_(hand), calibration_(calibration), config_(config), rng_(seed) {
  const PadLayout& d = hand_.distal_pad;
  across_full_ = across_weights(d, config_.spread_across_mm, 0, d.cols);
  across_narrow_ = across_weights(d, config_.spread_across_mm, (d.cols - d.narrow_cols) / 2, d.narrow_cols);
}

void TactileSynth::clear_loads() { load_counts_.fill(0.0); }

void TactileSynth::add_load(int matrix, double along_mm, double force_n) {
  const PadLayout& layout = matrix_layout(hand_, matrix);
  const int offset = matrix_offset(hand_, matrix);
  const double counts_per_n =
      config_.gain[matrix] / (calibration_.pressure_n_per_mm2_per_count * layout.pitch_mm * layout.pitch_mm);
  const double length_mm = layout.rows * layout.pitch_mm;
  // The elastomer spreads the load within the pad only: renormalise over its length, so a
  // contact at the pad's end is not partly lost off its edge.
  const double on_pad = gaussian_share(along_mm, config_.blur_along_mm, 0.0, length_mm);
  if (on_pad <= 1e-9) return;
  for (int row = 0; row < layout.rows; ++row) {
    const double centre = layout.row_center_mm(row);
    const double share = gaussian_share(along_mm, config_.blur_along_mm, centre - 0.5 * layout.pitch_mm,
                                        centre + 0.5 * layout.pitch_mm) /
                         on_pad;
    if (share < 1e-6) continue;
    const bool narrow = !layout.has_texel(row, 0);
    const std::array<double, kPadCols>& across = narrow ? across_narrow_ : across_full_;
    for (int col = 0; col < layout.cols; ++col) {
      load_counts_[offset + row * layout.cols + col] += force_n * share * across[col] * counts_per_n;
    }
  }
}

bool TactileSynth::advance(double dt_s) {
  const double alpha = 1.0 - std::exp(-dt_s / config_.lag_s);
  for (int i = 0; i < kFrameTexels; ++i) lagged_counts_[i] += alpha * (load_counts_[i] - lagged_counts_[i]);
  since_frame_s_ += dt_s;
  const double period_s = 1.0 / config_.frame_rate_hz;
  if (since_frame_s_ + 1e-9 < period_s) return false;
  since_frame_s_ -= period_s;
  for (int m = 0; m < kMatrices; ++m) {
    const PadLayout& layout = matrix_layout(hand_, m);
    const int offset = matrix_offset(hand_, m);
    for (int row = 0; row < layout.rows; ++row) {
      for (int col = 0; col < layout.cols; ++col) {
        const int i = offset + row * layout.cols + col;
        if (!layout.has_texel(row, col)) {
          frame_[i] = 0;  // the controller masks texels the pad does not have
          continue;
        }
        const double v = lagged_counts_[i] + config_.noise_counts * noise_(rng_);
        frame_[i] =
            static_cast<std::uint16_t>(std::clamp(std::lround(v), 0L, static_cast<long>(config_.saturation_counts)));
      }
    }
  }
  ++frames_;
  return true;
}

}  // namespace sdh::sim
