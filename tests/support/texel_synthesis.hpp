// SPDX-License-Identifier: Apache-2.0
#pragma once
// Renders a contact onto a pad's texels, for tests and benchmarks of the tactile path.

#include "sdh/geometry.hpp"
#include "sdh/tactile.hpp"

#include <cstdint>
#include <random>
#include <span>

namespace sdh::test {

struct ContactBlob {
  double along_mm = 20.0;  ///< centre along the surface from the joint end
  double across_mm = 0.0;  ///< centre across the pad
  double force_n = 2.0;    ///< total normal force to spread over the texels
  double spread_mm = 2.5;  ///< Gaussian standard deviation of the pressure
};

/// Texel values that the calibration reads back as `blob` (up to quantisation, texels below the
/// contact threshold and saturation). With `rng`, adds Gaussian noise of `noise_counts` to every
/// existing texel. Texels that the pad does not have stay 0.
void synthesize_pad(const PadLayout& layout, const TactileCalibration& calibration, const ContactBlob& blob,
                    std::span<std::uint16_t> texels, std::mt19937* rng = nullptr, double noise_counts = 0.0);

}  // namespace sdh::test
