// SPDX-License-Identifier: Apache-2.0
#pragma once
// The daemon's configured limits, from the "limits" object of its `status --json` reply: what
// the view shows beside the live values, and the age beyond which a reading is stale. A daemon
// older than this client sends none; every limit is then unknown.

#include <cstdint>
#include <optional>
#include <string_view>

namespace sdh::client {

struct DaemonLimits {
  std::optional<double> turn_step_deg;  ///< Δφ of one turn step
  std::optional<double> friction_coefficient;
  std::optional<double> max_squeeze_mm;
  std::optional<double> max_grip_force_n;
  std::optional<double> max_input_age_s;  ///< readings older than this the core does not act on
  std::optional<std::uint64_t> max_queued_steps;
};

/// The limits in the JSON text of a `status --json` reply (after "ok "); none when it is not a
/// JSON object or has no "limits" object. A limit that is absent or not a number stays unknown.
std::optional<DaemonLimits> parse_daemon_limits(std::string_view status_json);

}  // namespace sdh::client
