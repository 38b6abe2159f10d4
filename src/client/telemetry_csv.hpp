// SPDX-License-Identifier: Apache-2.0
#pragma once
// Telemetry records as CSV for `sdh-teleop record`: a header row naming the columns, then one
// row per record. The first column is the wall-clock time the client read the record (UTC, ISO
// 8601 with milliseconds), so a recording lines up with a lab notebook or a video; the daemon's
// own time_s counts from its start. Arrays take one column per element (pad_force_n_1,
// pad_force_n_2), the joints and targets one per axis of the hand (joint_axis1_deg,
// joint_axis2_deg, joint_axis5_deg, joint_axis6_deg), the force band its ends (force_band_min_n,
// force_band_max_n); the latched faults share one column, separated by spaces. Booleans are 1
// and 0; an absent field is an empty cell; a cell with a comma, a quote or a line break is quoted
// (RFC 4180).

#include "telemetry_record.hpp"

#include <chrono>
#include <optional>
#include <string>
#include <string_view>

namespace sdh::client {

/// The header row, newline included.
std::string csv_header();
/// The record's row, newline included, with as many cells as the header; `read_at` is when the
/// client read it.
std::string csv_row(const TelemetryRecord& record, std::chrono::system_clock::time_point read_at);
/// `read_at` as the wall_time_utc cell: "2026-03-14T09:26:53.589Z".
std::string utc_text(std::chrono::system_clock::time_point read_at);
/// `text` as one CSV cell.
std::string csv_cell(std::string_view text);

/// `record --seconds S`: keeps the records within S seconds of daemon time (time_s) of the
/// first one, so the recording covers the same span of the hand's session however the client
/// was scheduled. Without S every record is kept. A record without time_s is kept.
class RecordWindow {
 public:
  explicit RecordWindow(std::optional<double> seconds) : seconds_(seconds) {}
  /// False from the first record at or beyond S seconds on: the recording is complete.
  bool keeps(const TelemetryRecord& record);

 private:
  std::optional<double> seconds_;
  std::optional<double> first_time_s_;
  bool complete_ = false;
};

}  // namespace sdh::client
