// SPDX-License-Identifier: Apache-2.0
#include "daemon_limits.hpp"

#include <nlohmann/json.hpp>

namespace sdh::client {

std::optional<DaemonLimits> parse_daemon_limits(std::string_view status_json) {
  using nlohmann::json;
  const json parsed = json::parse(status_json, nullptr, /*allow_exceptions=*/false);
  if (!parsed.is_object()) return std::nullopt;  // a discarded parse is no object either
  const auto it = parsed.find("limits");
  if (it == parsed.end() || !it->is_object()) return std::nullopt;
  DaemonLimits limits;
  const auto number = [&](const char* name, std::optional<double>& out) {
    const auto v = it->find(name);
    if (v != it->end() && v->is_number()) out = v->get<double>();
  };
  number("turn_step_deg", limits.turn_step_deg);
  number("friction_coefficient", limits.friction_coefficient);
  number("max_squeeze_mm", limits.max_squeeze_mm);
  number("max_grip_force_n", limits.max_grip_force_n);
  number("max_input_age_s", limits.max_input_age_s);
  const auto steps = it->find("max_queued_steps");
  if (steps != it->end() && steps->is_number_unsigned()) limits.max_queued_steps = steps->get<std::uint64_t>();
  return limits;
}

}  // namespace sdh::client
