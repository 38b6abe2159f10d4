// SPDX-License-Identifier: Apache-2.0
#pragma once
// `sdh-teleop calibrate`: a fingertip pad's force scale from a known weight resting on it
// (README "Pad calibration"). The hand lies so that the pad faces up, nothing grasped, a mass
// of m grams on the pad's flat part; the pad's force is averaged over some seconds of the
// daemon's telemetry, divided by the scale it was read with (so the figure is what the pad
// itself reads, whatever the configuration says now), and the scale is m·g over that. The SDH2
// reports no motor currents, so a weight is the one known force a lab has at hand.
//
// Only what the telemetry says is used, so the same code judges a live daemon's `watch` lines
// and the lockstep tests' records.

#include "telemetry_record.hpp"

#include <array>
#include <optional>
#include <string>

namespace sdh::client {

/// Standard gravity; a lab's local g is within 0.3% of it anywhere on Earth.
constexpr double kStandardGravity_m_s2 = 9.80665;
/// What the daemon's configuration accepts for tactile.pad_scale.
constexpr double kMinPadScale = 0.25;
constexpr double kMaxPadScale = 4.0;
/// The reading's standard deviation over its mean above which the weight or the hand moved.
constexpr double kMaxSpread = 0.03;

struct PadCalibrationRequest {
  int finger = 0;  ///< the SDH2 finger whose fingertip pad carries the weight: 0 or 2
  double mass_g = 0.0;
  double seconds = 5.0;  ///< of the daemon's time, from the first reading taken
};

struct PadCalibrationResult {
  std::string error;                  ///< why there is no scale; empty when there is one
  int readings = 0;                   ///< telemetry records averaged
  double span_s = 0.0;                ///< the daemon time they cover
  double expected_n = 0.0;            ///< m·g
  double mean_n = 0.0;                ///< the pad's force as the daemon reported it (with old_scale)
  double spread = 0.0;                ///< standard deviation over mean
  double old_scale = 1.0;             ///< the scale the daemon read the pad with
  double scale = 0.0;                 ///< the new scale: expected_n / (mean_n / old_scale)
  std::array<double, 2> pad_scale{};  ///< the configuration's new tactile.pad_scale
  bool ok() const { return error.empty(); }
};

/// Takes telemetry records one by one until `seconds` of daemon time are covered, or one of
/// them shows that no calibration can be taken now (the hand holds something, the tactile link
/// is not up).
class PadCalibration {
 public:
  explicit PadCalibration(const PadCalibrationRequest& request);

  /// False once the calibration needs no more records: complete, or refused.
  bool add(const TelemetryRecord& record);
  bool done() const { return done_; }
  /// The scale, or why there is none (also before done(): "not enough readings").
  PadCalibrationResult result() const;

 private:
  bool refuse(std::string reason);

  PadCalibrationRequest request_;
  int pad_ = 0;  ///< index into the telemetry's pad arrays
  bool done_ = false;
  std::string refusal_;
  std::optional<double> first_time_s_;
  double last_time_s_ = 0.0;
  int readings_ = 0;
  int without_contact_ = 0;
  int max_saturated_ = 0;
  double sum_n_ = 0.0;
  double sum_sq_n_ = 0.0;
  std::array<double, 2> scale_{1.0, 1.0};
};

/// The configuration line for `pad_scale`, as the admin pastes it under [tactile].
std::string pad_scale_line(const std::array<double, 2>& pad_scale);
/// What `sdh-teleop calibrate` prints: the reading, the scale, and the line to write.
std::string describe(const PadCalibrationRequest& request, const PadCalibrationResult& result);

}  // namespace sdh::client
