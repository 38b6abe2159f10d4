// SPDX-License-Identifier: Apache-2.0
#pragma once
// One `watch` JSON line read back into a record (the fields of README "The command socket").
// Every field is optional: a daemon older or newer than this client may lack some, and a field
// that is absent is shown and recorded as absent rather than as a made-up zero. A number the
// daemon could not write (it writes `null` for a non-finite value) reads as NaN.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sdh::client {

struct TelemetryRecord {
  std::optional<std::uint64_t> tick;
  std::optional<double> time_s;  ///< the daemon's monotonic clock, since it started
  std::optional<std::string> state;
  std::optional<std::string> command;
  std::optional<std::string> event;
  std::optional<std::string> refusal;
  std::optional<bool> grasped;
  std::optional<double> orientation_deg;               ///< φ, clockwise negative
  std::optional<double> contact_segment_deg;           ///< the paper's φ, for comparison
  std::optional<std::array<double, 2>> pad_force_n;    ///< finger 0, finger 2
  std::optional<std::array<double, 2>> pad_scale;      ///< the force scale each pad was read with
  std::optional<std::array<double, 2>> pad_saturated;  ///< each pad's saturated texels
  std::optional<double> grasp_force_n;
  std::optional<bool> s_f;
  std::optional<bool> s_g;
  std::optional<bool> s_g_turn;                      ///< S_G of the turn planned that tick; absent (null) when none was
  std::optional<std::array<double, 4>> joints_deg;   ///< axes 1, 2, 5, 6 as measured
  std::optional<std::array<double, 4>> targets_deg;  ///< axes 1, 2, 5, 6 as commanded
  std::optional<double> squeeze_mm;
  std::optional<std::uint64_t> queued_steps;
  std::optional<std::vector<std::string>> faults;  ///< latched fault names; empty: none
  std::optional<std::string> joint_link;           ///< down, bringup, up
  std::optional<std::string> tactile_link;
  std::optional<std::string> axes;        ///< off, powering, ready
  std::optional<std::string> after_axes;  ///< close or open, run once the axes are ready; none
  std::optional<double> joints_age_s;     ///< age of the newest joint reading
  std::optional<double> tactile_age_s;
  std::optional<std::array<double, 2>> contact_along_mm;  ///< each pad's contact from its joint end
  std::optional<std::string> slip;                    ///< the kind of a slip seen that tick; absent (null) when none
  std::optional<double> slip_distance_mm;             ///< how far its contact moved
  std::optional<double> grip_raise_n;                 ///< how far slips have raised the force band
  std::optional<std::array<double, 2>> force_band_n;  ///< [F_min, F_max] the grip is held in now
  std::optional<double> orientation_uncertainty_deg;
  std::optional<bool> orientation_trusted;
};

struct TelemetryParse {
  std::optional<TelemetryRecord> record;
  std::string error;  ///< why there is no record: names the field and what was wrong with it
};

/// Reads one telemetry line. Not JSON, not an object, or a known field of the wrong type (a
/// string where a number belongs, an array of the wrong length) is an error and gives no
/// record; fields this client does not know are ignored.
TelemetryParse parse_telemetry_line(std::string_view line);

}  // namespace sdh::client
