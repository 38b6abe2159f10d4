// SPDX-License-Identifier: Apache-2.0
#pragma once
// The orientation φ the operator reads, across the daemon's fresh starts. A `clear` of latched
// faults gives the daemon a new core, and a restarted daemon starts one; either takes over the
// grasp it finds with φ = 0 there (Core::resume_grasp). The daemon keeps no φ across those, but
// this view saw the last one: when the grasp taken over is the one held before — each contact
// within kSameContact_mm of where it was on its pad, each joint within kSameJoint_deg — the view
// adds the φ it showed then, with its uncertainty, so the reading carries on. Otherwise it says
// plainly that φ restarted at 0, and why. A new grasp (a close) has a reference of its own.

#include "telemetry_record.hpp"

#include <optional>
#include <string>

namespace sdh::client {

/// A contact that moved less than this on its pad, and joints that moved less than this, hold
/// the object as they did: well above the pads' noise (a texel row is 3.4 mm, barycentres move
/// tenths), well below a turn step's rolling over a few steps.
constexpr double kSameContact_mm = 1.0;
constexpr double kSameJoint_deg = 0.5;

struct OrientationShown {
  std::optional<double> deg;
  std::optional<double> uncertainty_deg;
  bool trusted = true;
  /// Empty, or what happened to the reference at the last fresh start.
  std::string note;
  bool restarted = false;  ///< the note says φ restarted: worth the eye
};

class OrientationView {
 public:
  /// Each telemetry record, in order, across connections to the daemon.
  void on_record(const TelemetryRecord& record);
  /// What to show for the latest record.
  OrientationShown shown() const;

 private:
  enum class Cause : unsigned char { clear, restart };
  void take_over(const TelemetryRecord& record);
  void forget();

  std::optional<TelemetryRecord> latest_;
  /// A fresh start seen while a grasp was held, and that grasp's last record: the new core's
  /// first grasped record decides whether it is the same grasp.
  std::optional<Cause> pending_;
  std::optional<TelemetryRecord> held_before_;
  OrientationShown shown_before_;
  double carried_deg_ = 0.0;
  double carried_uncertainty_deg_ = 0.0;
  bool carried_untrusted_ = false;
  std::string note_;
  bool restarted_ = false;
};

}  // namespace sdh::client
