// SPDX-License-Identifier: Apache-2.0
#include "telemetry_csv.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <ctime>

namespace sdh::client {

namespace {

/// One row under construction; every cell goes through here so the separators stay right.
class Row {
 public:
  void cell(std::string_view text) {
    if (!first_) row_ += ',';
    first_ = false;
    row_ += csv_cell(text);
  }
  void number(double v) {
    if (std::isnan(v)) return cell("nan");
    // Shortest text that reads back as the same double: the daemon's three decimals survive.
    char buffer[32];
    const auto r = std::to_chars(buffer, buffer + sizeof buffer, v);
    cell(std::string_view(buffer, static_cast<std::size_t>(r.ptr - buffer)));
  }
  void number(const std::optional<double>& v) { v ? number(*v) : cell(""); }
  void count(const std::optional<std::uint64_t>& v) { cell(v ? std::to_string(*v) : ""); }
  void text(const std::optional<std::string>& v) { cell(v ? *v : ""); }
  void flag(const std::optional<bool>& v) { cell(v ? (*v ? "1" : "0") : ""); }
  template <std::size_t N>
  void numbers(const std::optional<std::array<double, N>>& v) {
    for (std::size_t i = 0; i < N; ++i) v ? number((*v)[i]) : cell("");
  }
  void names(const std::optional<std::vector<std::string>>& v) {
    std::string joined;
    if (v) {
      for (const std::string& name : *v) joined += (joined.empty() ? "" : " ") + name;
    }
    cell(joined);
  }
  std::string finish() { return row_ + '\n'; }

 private:
  std::string row_;
  bool first_ = true;
};

/// The hand's axes that the joints_deg and targets_deg arrays hold, in their order.
constexpr int kAxes[] = {1, 2, 5, 6};

}  // namespace

std::string csv_header() {
  Row h;
  for (const char* name :
       {"wall_time_utc", "tick", "time_s", "state", "command", "event", "refusal", "grasped", "orientation_deg",
        "contact_segment_deg", "pad_force_n_1", "pad_force_n_2", "grasp_force_n", "s_f", "s_g", "s_g_turn"}) {
    h.cell(name);
  }
  for (const char* array : {"joint", "target"}) {
    for (const int axis : kAxes) h.cell(std::string(array) + "_axis" + std::to_string(axis) + "_deg");
  }
  for (const char* name :
       {"squeeze_mm", "queued_steps", "faults", "joint_link", "tactile_link", "joints_age_s", "tactile_age_s",
        "contact_along_mm_1", "contact_along_mm_2", "slip", "slip_distance_mm", "grip_raise_n", "force_band_min_n",
        "force_band_max_n", "orientation_uncertainty_deg", "orientation_trusted"}) {
    h.cell(name);
  }
  return h.finish();
}

std::string csv_row(const TelemetryRecord& r, std::chrono::system_clock::time_point read_at) {
  Row row;
  row.cell(utc_text(read_at));
  row.count(r.tick);
  row.number(r.time_s);
  row.text(r.state);
  row.text(r.command);
  row.text(r.event);
  row.text(r.refusal);
  row.flag(r.grasped);
  row.number(r.orientation_deg);
  row.number(r.contact_segment_deg);
  row.numbers(r.pad_force_n);
  row.number(r.grasp_force_n);
  row.flag(r.s_f);
  row.flag(r.s_g);
  row.flag(r.s_g_turn);
  row.numbers(r.joints_deg);
  row.numbers(r.targets_deg);
  row.number(r.squeeze_mm);
  row.count(r.queued_steps);
  row.names(r.faults);
  row.text(r.joint_link);
  row.text(r.tactile_link);
  row.number(r.joints_age_s);
  row.number(r.tactile_age_s);
  row.numbers(r.contact_along_mm);
  row.text(r.slip);
  row.number(r.slip_distance_mm);
  row.number(r.grip_raise_n);
  row.numbers(r.force_band_n);
  row.number(r.orientation_uncertainty_deg);
  row.flag(r.orientation_trusted);
  return row.finish();
}

std::string utc_text(std::chrono::system_clock::time_point read_at) {
  using namespace std::chrono;
  const auto second = floor<seconds>(read_at);
  const auto millis = duration_cast<milliseconds>(read_at - second).count();
  const std::time_t t = system_clock::to_time_t(second);
  std::tm utc{};
  gmtime_r(&t, &utc);
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", utc.tm_year + 1900, utc.tm_mon + 1,
                utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec, static_cast<int>(millis));
  return buffer;
}

std::string csv_cell(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + '"';
}

bool RecordWindow::keeps(const TelemetryRecord& record) {
  if (complete_) return false;
  if (!seconds_ || !record.time_s || std::isnan(*record.time_s)) return true;
  if (!first_time_s_) first_time_s_ = record.time_s;
  complete_ = *record.time_s - *first_time_s_ >= *seconds_;
  return !complete_;
}

}  // namespace sdh::client
