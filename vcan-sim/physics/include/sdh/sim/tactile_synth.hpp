// SPDX-License-Identifier: Apache-2.0
#pragma once
// DSACON32m frames synthesised from contact loads on the six pads.
//
// Each contact load (a normal force at a place along a pad) becomes a pressure patch: blurred
// along the pad by the elastomer (Gaussian, integrated over each texel), and across it centred
// on the pad's middle, since the planar objects cover the pad's whole width and the pads are
// crowned across. Texel forces become counts through the project's TactileCalibration, so
// process_pad() reads the force back; then a first-order lag, noise, 12-bit quantisation and
// saturation, and frames are published at the controller's frame rate.

#include "sdh/geometry.hpp"
#include "sdh/tactile.hpp"

#include <array>
#include <cstdint>
#include <random>

namespace sdh::sim {

constexpr int kMatrices = 6;  ///< finger·2 + part; part 0 proximal, 1 distal
constexpr int kFrameTexels = 486;
using TactileFrame = std::array<std::uint16_t, kFrameTexels>;

struct TactileConfig {
  /// σ of the elastomer's spread along the pad. Wider blurs spill force into neighbouring rows
  /// below the contact threshold, which process_pad() then misses.
  double blur_along_mm = 0.7;
  /// σ across the pad about its centre line: a planar object bears mostly on the middle two
  /// columns (an approximation of the crowned pad; it keeps the texels of a 2 N contact well
  /// above the 80-count threshold).
  double spread_across_mm = 1.2;
  double lag_s = 0.03;        ///< first-order time constant of the sensor
  double noise_counts = 4.0;  ///< σ of additive noise on every texel
  std::uint16_t saturation_counts = 3500;
  double frame_rate_hz = 30.0;
  /// Each matrix's sensitivity against the calibration (index finger·2 + part): its texels read
  /// what the calibration would give for their force, times this. 1 reads true; another value
  /// plays a pad whose true scale differs from the configured one (sdh-sim --pad-scale), which
  /// the pad calibration is to find. Saturation still comes at saturation_counts.
  std::array<double, kMatrices> gain{1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
};

/// Offset of matrix m's first texel in a frame, and the layout of that matrix.
int matrix_offset(const HandGeometry& hand, int matrix);
const PadLayout& matrix_layout(const HandGeometry& hand, int matrix);

class TactileSynth {
 public:
  TactileSynth(const HandGeometry& hand, const TactileCalibration& calibration, const TactileConfig& config,
               std::uint32_t seed);

  /// Starts collecting the loads of one physics step.
  void clear_loads();
  /// A normal force on matrix `matrix` at `along_mm` from the pad's joint end.
  void add_load(int matrix, double along_mm, double force_n);
  /// Lets the sensor follow this step's loads for dt; publishes a frame when one is due.
  /// Returns true when a new frame was published.
  bool advance(double dt_s);

  const TactileFrame& frame() const { return frame_; }
  std::uint32_t frames_published() const { return frames_; }

 private:
  HandGeometry hand_;
  TactileCalibration calibration_;
  TactileConfig config_;
  std::mt19937 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
  std::array<double, kFrameTexels> load_counts_{};  ///< what the texels would read without lag
  std::array<double, kFrameTexels> lagged_counts_{};
  /// Across-pad weights per column, for full-width rows and for the narrow tip rows.
  std::array<double, kPadCols> across_full_{};
  std::array<double, kPadCols> across_narrow_{};
  TactileFrame frame_{};
  double since_frame_s_ = 0.0;
  std::uint32_t frames_ = 0;
};

}  // namespace sdh::sim
