// SPDX-License-Identifier: Apache-2.0
#include "telemetry.hpp"

#include <charconv>
#include <cmath>
#include <cstring>

namespace sdh::daemon {

namespace {

/// Appends to a fixed buffer; remembers overflow instead of writing past the end.
class JsonWriter {
 public:
  explicit JsonWriter(std::span<char> out) : out_(out) {}
  void raw(const char* text) { append(text, std::strlen(text)); }
  void key(const char* name) {
    raw(first_ ? "{\"" : ",\"");
    first_ = false;
    raw(name);
    raw("\":");
  }
  void string(const char* value) {
    raw("\"");
    raw(value);  // only the project's own fixed names go through here: nothing to escape
    raw("\"");
  }
  void boolean(bool v) { raw(v ? "true" : "false"); }
  void integer(std::uint64_t v) {
    char buffer[24];
    const auto r = std::to_chars(buffer, buffer + sizeof buffer, v);
    append(buffer, static_cast<std::size_t>(r.ptr - buffer));
  }
  void number(double v) {
    if (!std::isfinite(v)) return raw("null");  // JSON has no infinity: "no reading yet"
    char buffer[32];
    // Three decimals: finer than the texel pitch and encoder resolution can tell apart.
    const auto r = std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::fixed, 3);
    if (r.ec != std::errc{}) return raw("null");
    append(buffer, static_cast<std::size_t>(r.ptr - buffer));
  }
  template <std::size_t N>
  void numbers(const std::array<double, N>& values) {
    raw("[");
    for (std::size_t i = 0; i < N; ++i) {
      if (i) raw(",");
      number(values[i]);
    }
    raw("]");
  }
  std::size_t finish() {
    raw("}\n");
    return overflow_ ? 0 : used_;
  }

 private:
  void append(const char* text, std::size_t n) {
    if (used_ + n > out_.size()) {
      overflow_ = true;
      return;
    }
    std::memcpy(out_.data() + used_, text, n);
    used_ += n;
  }
  std::span<char> out_;
  std::size_t used_ = 0;
  bool first_ = true;
  bool overflow_ = false;
};

}  // namespace

Telemetry make_telemetry(std::uint64_t tick, const Inputs& in, const Outputs& out, int queued_steps) {
  Telemetry t;
  t.tick = tick;
  t.time_s = in.time_s;
  t.state = out.state;
  t.command = out.command;
  t.refusal = out.refusal;
  t.event = out.event;
  t.grasp_established = out.grasp_established;
  t.orientation_deg = rad_to_deg(out.orientation_rad);
  t.contact_segment_deg = rad_to_deg(out.contact_segment_rad);
  for (int i = 0; i < kFingers; ++i) {
    t.pad_force_n[i] = in.contacts[i].present ? in.contacts[i].force_n : 0.0;
    t.pad_saturated[i] = in.contacts[i].present ? in.contacts[i].saturated : 0;
  }
  t.grasp_force_n = out.grasp_force_n;
  t.force_signal = out.force_signal;
  t.friction_signal = out.current_friction.holds;
  if (out.planned_friction) t.turn_friction_signal = out.planned_friction->holds;
  for (int i = 0; i < kFingers; ++i) {
    t.joints_deg[2 * i] = rad_to_deg(in.joints[i].proximal_rad);
    t.joints_deg[2 * i + 1] = rad_to_deg(in.joints[i].distal_rad);
    t.targets_deg[2 * i] = rad_to_deg(out.targets[i].proximal_rad);
    t.targets_deg[2 * i + 1] = rad_to_deg(out.targets[i].distal_rad);
  }
  t.squeeze_mm = out.squeeze_mm;
  t.contact_along_mm = out.contact_along_mm;
  t.slip = out.slip;
  t.grip_raise_n = out.grip_raise_n;
  t.force_band_n = out.force_band_n;
  t.orientation_uncertainty_deg = rad_to_deg(out.orientation_uncertainty_rad);
  t.orientation_trusted = out.orientation_trusted;
  t.queued_steps = queued_steps;
  return t;
}

std::size_t write_json_line(const Telemetry& t, std::span<char> out) {
  JsonWriter w(out);
  w.key("tick"), w.integer(t.tick);
  w.key("time_s"), w.number(t.time_s);
  w.key("state"), w.string(to_string(t.state));
  w.key("command"), w.string(to_string(t.command));
  w.key("event"), w.string(to_string(t.event));
  w.key("refusal"), w.string(to_string(t.refusal));
  w.key("grasped"), w.boolean(t.grasp_established);
  w.key("orientation_deg"), w.number(t.orientation_deg);
  w.key("contact_segment_deg"), w.number(t.contact_segment_deg);
  w.key("pad_force_n"), w.numbers(t.pad_force_n);
  w.key("pad_scale"), w.numbers(t.pad_scale);
  w.key("pad_saturated"), w.raw("[");
  for (int i = 0; i < kFingers; ++i) {
    if (i) w.raw(",");
    w.integer(static_cast<std::uint64_t>(t.pad_saturated[i] < 0 ? 0 : t.pad_saturated[i]));
  }
  w.raw("]");
  w.key("grasp_force_n"), w.number(t.grasp_force_n);
  w.key("s_f"), w.boolean(t.force_signal);
  w.key("s_g"), w.boolean(t.friction_signal);
  w.key("s_g_turn");
  if (t.turn_friction_signal)
    w.boolean(*t.turn_friction_signal);
  else
    w.raw("null");
  w.key("joints_deg"), w.numbers(t.joints_deg);
  w.key("targets_deg"), w.numbers(t.targets_deg);
  w.key("squeeze_mm"), w.number(t.squeeze_mm);
  w.key("contact_along_mm"), w.numbers(t.contact_along_mm);
  w.key("slip");
  if (t.slip.detected()) {
    w.raw("{\"kind\":"), w.string(to_string(t.slip.kind));
    w.raw(",\"pad\":"), w.integer(static_cast<std::uint64_t>(t.slip.pad < 0 ? 0 : t.slip.pad));
    w.raw(",\"distance_mm\":"), w.number(t.slip.distance_mm);
    w.raw(",\"speed_mm_s\":"), w.number(t.slip.speed_mm_s);
    w.raw(",\"force_drop_n\":"), w.number(t.slip.force_drop_n);
    w.raw(",\"along_mm\":"), w.numbers(t.slip.along_mm);
    w.raw("}");
  } else {
    w.raw("null");
  }
  w.key("grip_raise_n"), w.number(t.grip_raise_n);
  w.key("force_band_n"), w.numbers(t.force_band_n);
  w.key("orientation_uncertainty_deg"), w.number(t.orientation_uncertainty_deg);
  w.key("orientation_trusted"), w.boolean(t.orientation_trusted);
  w.key("queued_steps"), w.integer(static_cast<std::uint64_t>(t.queued_steps < 0 ? 0 : t.queued_steps));
  w.key("faults"), w.raw("[");
  bool first = true;
  for (const Fault fault : kAllFaults) {
    if (!t.faults.has(fault)) continue;
    if (!first) w.raw(",");
    w.string(to_string(fault));
    first = false;
  }
  w.raw("]");
  w.key("joint_link"), w.string(to_string(t.joint_link));
  w.key("tactile_link"), w.string(to_string(t.tactile_link));
  w.key("axes"), w.string(to_string(t.axes));
  w.key("after_axes"), w.string(to_string(t.after_axes));
  w.key("joints_age_s"), w.number(t.joints_age_s);
  w.key("tactile_age_s"), w.number(t.tactile_age_s);
  w.key("joint_exchanges_per_s"), w.number(t.joint_exchanges_per_s);
  w.key("pace"), w.raw("{\"step\":"), w.integer(t.pace.step);
  w.raw(",\"refused\":"), w.boolean(t.pace.refused);
  w.raw(",\"taken_s\":"), w.number(t.pace.taken_s);
  w.raw(",\"planned_s\":"), w.number(t.pace.planned_s);
  w.raw(",\"sent_s\":"), w.number(t.pace.sent_s);
  w.raw(",\"answered_s\":"), w.number(t.pace.answered_s);
  w.raw(",\"move_end_s\":"), w.number(t.pace.move_end_s);
  w.raw(",\"frame_s\":"), w.number(t.pace.frame_s);
  w.raw(",\"ready_s\":"), w.number(t.pace.ready_s);
  w.raw("}");
  return w.finish();
}

}  // namespace sdh::daemon
