// SPDX-License-Identifier: Apache-2.0
#include "telemetry_record.hpp"

#include <nlohmann/json.hpp>

#include <limits>

namespace sdh::client {

namespace {

using nlohmann::json;

/// Reads the fields of one JSON object; the first wrong one is kept as the error.
class FieldReader {
 public:
  explicit FieldReader(const json& object) : object_(object) {}

  const std::string& error() const { return error_; }

  void number(const char* name, std::optional<double>& out) {
    const json* v = find(name);
    if (!v) return;
    double value = 0.0;
    if (!to_number(*v, value)) return fail(name, "expected a number");
    out = value;
  }
  void count(const char* name, std::optional<std::uint64_t>& out) {
    const json* v = find(name);
    if (!v) return;
    if (!v->is_number_unsigned()) return fail(name, "expected a count (an integer of 0 or more)");
    out = v->get<std::uint64_t>();
  }
  void text(const char* name, std::optional<std::string>& out) {
    const json* v = find(name);
    if (!v) return;
    if (!v->is_string()) return fail(name, "expected a string");
    out = v->get<std::string>();
  }
  void flag(const char* name, std::optional<bool>& out) {
    const json* v = find(name);
    if (!v) return;
    if (!v->is_boolean()) return fail(name, "expected true or false");
    out = v->get<bool>();
  }
  /// A flag that is null when it does not apply: left absent then.
  void flag_or_null(const char* name, std::optional<bool>& out) {
    const json* v = find(name);
    if (!v || v->is_null()) return;
    flag(name, out);
  }
  template <std::size_t N>
  void numbers(const char* name, std::optional<std::array<double, N>>& out) {
    const json* v = find(name);
    if (!v) return;
    const std::string expected = "expected an array of " + std::to_string(N) + " numbers";
    if (!v->is_array() || v->size() != N) return fail(name, expected);
    std::array<double, N> values{};
    for (std::size_t i = 0; i < N; ++i) {
      if (!to_number((*v)[i], values[i])) return fail(name, expected);
    }
    out = values;
  }
  /// An object of the daemon's own (the slip's evidence), or null: its kind and distance.
  void slip(const char* name, std::optional<std::string>& kind, std::optional<double>& distance_mm) {
    const json* v = find(name);
    if (!v || v->is_null()) return;
    if (!v->is_object()) return fail(name, "expected an object or null");
    FieldReader inner(*v);
    inner.text("kind", kind);
    inner.number("distance_mm", distance_mm);
    if (!inner.error().empty()) return fail(name, inner.error());
    if (!kind) return fail(name, "expected a kind");
  }
  void names(const char* name, std::optional<std::vector<std::string>>& out) {
    const json* v = find(name);
    if (!v) return;
    if (!v->is_array()) return fail(name, "expected an array of names");
    std::vector<std::string> values;
    for (const json& element : *v) {
      if (!element.is_string()) return fail(name, "expected an array of names");
      values.push_back(element.get<std::string>());
    }
    out = std::move(values);
  }

 private:
  /// The field, or null when it is absent or an earlier field already failed.
  const json* find(const char* name) const {
    if (!error_.empty()) return nullptr;
    const auto it = object_.find(name);
    return it == object_.end() ? nullptr : &*it;
  }
  static bool to_number(const json& v, double& out) {
    if (v.is_null()) {
      out = std::numeric_limits<double>::quiet_NaN();
      return true;
    }
    if (!v.is_number()) return false;
    out = v.get<double>();
    return true;
  }
  void fail(const char* name, const std::string& what) { error_ = std::string("field '") + name + "': " + what; }

  const json& object_;
  std::string error_;
};

}  // namespace

TelemetryParse parse_telemetry_line(std::string_view line) {
  const json parsed = json::parse(line, nullptr, /*allow_exceptions=*/false);
  if (parsed.is_discarded()) return {std::nullopt, "not JSON"};
  if (!parsed.is_object()) return {std::nullopt, "not a JSON object"};

  TelemetryRecord r;
  FieldReader f(parsed);
  f.count("tick", r.tick);
  f.number("time_s", r.time_s);
  f.text("state", r.state);
  f.text("command", r.command);
  f.text("event", r.event);
  f.text("refusal", r.refusal);
  f.flag("grasped", r.grasped);
  f.number("orientation_deg", r.orientation_deg);
  f.number("contact_segment_deg", r.contact_segment_deg);
  f.numbers("pad_force_n", r.pad_force_n);
  f.numbers("pad_scale", r.pad_scale);
  f.numbers("pad_saturated", r.pad_saturated);
  f.number("grasp_force_n", r.grasp_force_n);
  f.flag("s_f", r.s_f);
  f.flag("s_g", r.s_g);
  f.flag_or_null("s_g_turn", r.s_g_turn);
  f.numbers("joints_deg", r.joints_deg);
  f.numbers("targets_deg", r.targets_deg);
  f.number("squeeze_mm", r.squeeze_mm);
  f.count("queued_steps", r.queued_steps);
  f.names("faults", r.faults);
  f.text("joint_link", r.joint_link);
  f.text("tactile_link", r.tactile_link);
  f.text("axes", r.axes);
  f.text("after_axes", r.after_axes);
  f.number("joints_age_s", r.joints_age_s);
  f.number("tactile_age_s", r.tactile_age_s);
  f.numbers("contact_along_mm", r.contact_along_mm);
  f.slip("slip", r.slip, r.slip_distance_mm);
  f.number("grip_raise_n", r.grip_raise_n);
  f.numbers("force_band_n", r.force_band_n);
  f.number("orientation_uncertainty_deg", r.orientation_uncertainty_deg);
  f.flag("orientation_trusted", r.orientation_trusted);
  if (!f.error().empty()) return {std::nullopt, f.error()};
  return {std::move(r), ""};
}

}  // namespace sdh::client
