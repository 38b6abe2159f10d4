// SPDX-License-Identifier: Apache-2.0
#include "flight_file.hpp"

#include "sdh/version.hpp"

#include <array>
#include <bit>
#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <type_traits>

namespace sdh::daemon {

namespace {

static_assert(std::endian::native == std::endian::little, "the dump file is little-endian, as this machine is");

template <class T>
void put(std::ofstream& out, const T& value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof value);
}

/// Reads the bytes of a T into `value`: a T made by its default or copy constructor first, so
/// that its bytes are then overwritten with those of another T of this build (see the header).
template <class T>
bool get(std::ifstream& in, T& value) {
  std::array<char, sizeof(T)> bytes{};
  if (!in.read(bytes.data(), bytes.size())) return false;
  std::memcpy(static_cast<void*>(&value), bytes.data(), sizeof(T));
  return true;
}

FileHeader make_header(DumpCause cause, bool with_core, std::uint64_t count, std::uint64_t first_tick,
                       double loop_rate_hz, double written_unix_s) {
  FileHeader h;
  std::memcpy(h.magic, kFlightMagic, sizeof h.magic);
  h.cause = static_cast<std::uint32_t>(cause);
  h.flags = with_core ? 1u : 0u;
  h.record_count = count;
  h.first_tick = first_tick;
  h.loop_rate_hz = loop_rate_hz;
  h.written_unix_s = written_unix_s;
  std::snprintf(h.program_version, sizeof h.program_version, "%s", sdh::kVersion);
  return h;
}

bool finish(std::ofstream& out, const std::string& path, std::string& error) {
  out.flush();
  if (!out) {
    error = path + ": " + std::strerror(errno);
    return false;
  }
  return true;
}

// Bit-for-bit comparison, field by field: padding is never looked at.
struct Comparer {
  const char* field = nullptr;
  std::string a_text, b_text;

  template <class T>
  void same(const char* name, const T& a, const T& b) {
    if (field) return;
    if constexpr (std::is_floating_point_v<T>) {
      if (std::memcmp(&a, &b, sizeof a) == 0) return;
      char text[64];
      std::snprintf(text, sizeof text, "%.17g", a);
      a_text = text;
      std::snprintf(text, sizeof text, "%.17g", b);
      b_text = text;
    } else {
      if (a == b) return;
      a_text = std::to_string(static_cast<long long>(a));
      b_text = std::to_string(static_cast<long long>(b));
    }
    field = name;
  }
  void joints(const char* name, const OpposedJoints& a, const OpposedJoints& b) {
    for (std::size_t f = 0; f < a.size(); ++f) {
      same(name, a[f].proximal_rad, b[f].proximal_rad);
      same(name, a[f].distal_rad, b[f].distal_rad);
    }
  }
  template <std::size_t N>
  void doubles(const char* name, const std::array<double, N>& a, const std::array<double, N>& b) {
    for (std::size_t i = 0; i < N; ++i) same(name, a[i], b[i]);
  }
  void friction(const char* name, const FrictionCheck& a, const FrictionCheck& b) {
    same(name, a.holds, b.holds);
    doubles(name, a.normal_angle_rad, b.normal_angle_rad);
    same(name, a.cone_half_angle_rad, b.cone_half_angle_rad);
  }
};

}  // namespace

bool write_dump(const std::string& path, const FlightRecorder& ring, const CoreConfig& config, double loop_rate_hz,
                DumpCause cause, double written_unix_s, std::size_t& records, std::string& error) {
  const std::optional<FlightRecorder::Start> start = ring.replay_start();
  if (!start) {
    error = "the ring holds no record to replay from yet (the core has not stepped since it started afresh)";
    return false;
  }
  records = ring.size() - start->index;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) {
    error = path + ": " + std::strerror(errno);
    return false;
  }
  put(out, make_header(cause, start->core != nullptr, records, ring.record(start->index).tick, loop_rate_hz,
                       written_unix_s));
  put(out, config);
  if (start->core) put(out, *start->core);
  for (std::size_t i = start->index; i < ring.size(); ++i) put(out, ring.record(i));
  return finish(out, path, error);
}

bool write_dump(const std::string& path, const FlightDump& dump, std::string& error) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) {
    error = path + ": " + std::strerror(errno);
    return false;
  }
  FileHeader h = dump.header;
  h.flags = dump.core ? 1u : 0u;
  h.record_count = dump.records.size();
  put(out, h);
  put(out, dump.config);
  if (dump.core) put(out, *dump.core);
  for (const TickRecord& r : dump.records) put(out, r);
  return finish(out, path, error);
}

std::optional<FlightDump> read_dump(const std::string& path, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = path + ": " + std::strerror(errno);
    return std::nullopt;
  }
  FlightDump dump;
  FileHeader& h = dump.header;
  if (!get(in, h) || std::memcmp(h.magic, kFlightMagic, sizeof h.magic) != 0) {
    error = path + ": not a flight recorder dump (no SDHFLT header)";
    return std::nullopt;
  }
  if (h.version != kFlightVersion) {
    error = path + ": dump version " + std::to_string(h.version) + ", this build reads version " +
            std::to_string(kFlightVersion);
    return std::nullopt;
  }
  const FileHeader mine;
  const std::array<std::pair<const char*, std::pair<std::uint32_t, std::uint32_t>>, 6> sizes{{
      {"FileHeader", {h.header_bytes, mine.header_bytes}},
      {"CoreConfig", {h.core_config_bytes, mine.core_config_bytes}},
      {"Core", {h.core_bytes, mine.core_bytes}},
      {"TickRecord", {h.record_bytes, mine.record_bytes}},
      {"Inputs", {h.inputs_bytes, mine.inputs_bytes}},
      {"Outputs", {h.outputs_bytes, mine.outputs_bytes}},
  }};
  for (const auto& [name, size] : sizes) {
    if (size.first != size.second) {
      error = path + ": written with a " + name + " of " + std::to_string(size.first) + " bytes, this build's has " +
              std::to_string(size.second) + " (the core changed since: re-record it, README \"Flight recorder\")";
      return std::nullopt;
    }
  }
  if (!get(in, dump.config)) {
    error = path + ": truncated in the core's configuration";
    return std::nullopt;
  }
  if (h.flags & 1u) {
    dump.core.emplace(dump.config);
    if (!get(in, *dump.core)) {
      error = path + ": truncated in the core's state";
      return std::nullopt;
    }
  }
  if (h.record_count > (std::uint64_t{1} << 24)) {
    error = path + ": " + std::to_string(h.record_count) + " records is more than any ring holds";
    return std::nullopt;
  }
  dump.records.resize(static_cast<std::size_t>(h.record_count));
  for (std::size_t i = 0; i < dump.records.size(); ++i) {
    if (!get(in, dump.records[i])) {
      error = path + ": truncated at record " + std::to_string(i) + " of " + std::to_string(h.record_count);
      return std::nullopt;
    }
  }
  if (in.peek() != std::char_traits<char>::eof()) {
    error = path + ": bytes after the last of " + std::to_string(h.record_count) + " records";
    return std::nullopt;
  }
  if (!dump.core && !dump.records.empty() && !(dump.records[0].flags & kFreshCore)) {
    error = path + ": no core state, and the first record's core was not fresh";
    return std::nullopt;
  }
  return dump;
}

const char* first_difference(const Outputs& a, const Outputs& b, std::string& a_text, std::string& b_text) {
  // Every field of Outputs is compared below: one added there must be added here too.
  static_assert(sizeof(Outputs) == 320, "Outputs changed: compare its new fields in first_difference");
  Comparer c;
  c.same("state", a.state, b.state);
  c.joints("targets", a.targets, b.targets);
  c.same("targets_changed", a.targets_changed, b.targets_changed);
  c.same("command", a.command, b.command);
  c.same("refusal", a.refusal, b.refusal);
  c.same("event", a.event, b.event);
  c.same("inputs_fresh", a.inputs_fresh, b.inputs_fresh);
  c.same("both_contacts", a.both_contacts, b.both_contacts);
  for (std::size_t f = 0; f < a.contact_points_mm.size(); ++f) {
    c.same("contact_points_mm", a.contact_points_mm[f].x(), b.contact_points_mm[f].x());
    c.same("contact_points_mm", a.contact_points_mm[f].y(), b.contact_points_mm[f].y());
  }
  c.same("grasp_force_n", a.grasp_force_n, b.grasp_force_n);
  c.same("contact_distance_mm", a.contact_distance_mm, b.contact_distance_mm);
  c.same("force_signal", a.force_signal, b.force_signal);
  c.friction("current_friction", a.current_friction, b.current_friction);
  c.same("planned_friction", a.planned_friction.has_value(), b.planned_friction.has_value());
  if (a.planned_friction && b.planned_friction)
    c.friction("planned_friction", *a.planned_friction, *b.planned_friction);
  c.same("grasp_established", a.grasp_established, b.grasp_established);
  c.same("orientation_rad", a.orientation_rad, b.orientation_rad);
  c.same("contact_segment_rad", a.contact_segment_rad, b.contact_segment_rad);
  c.same("squeeze_mm", a.squeeze_mm, b.squeeze_mm);
  c.doubles("contact_along_mm", a.contact_along_mm, b.contact_along_mm);
  c.same("slip.kind", a.slip.kind, b.slip.kind);
  c.same("slip.pad", a.slip.pad, b.slip.pad);
  c.same("slip.distance_mm", a.slip.distance_mm, b.slip.distance_mm);
  c.same("slip.speed_mm_s", a.slip.speed_mm_s, b.slip.speed_mm_s);
  c.same("slip.force_drop_n", a.slip.force_drop_n, b.slip.force_drop_n);
  c.doubles("slip.along_mm", a.slip.along_mm, b.slip.along_mm);
  c.same("grip_raise_n", a.grip_raise_n, b.grip_raise_n);
  c.doubles("force_band_n", a.force_band_n, b.force_band_n);
  c.same("orientation_uncertainty_rad", a.orientation_uncertainty_rad, b.orientation_uncertainty_rad);
  c.same("orientation_trusted", a.orientation_trusted, b.orientation_trusted);
  a_text = c.a_text;
  b_text = c.b_text;
  return c.field;
}

ReplayResult replay(const FlightDump& dump) {
  ReplayResult result;
  result.records = dump.records.size();
  Core core = dump.core ? *dump.core : Core(dump.config);
  for (std::size_t i = 0; i < dump.records.size(); ++i) {
    const TickRecord& r = dump.records[i];
    if (!(r.flags & kStepped)) continue;  // the core did not step: nothing changed in it
    const auto differ = [&](const char* field, std::string recorded, std::string replayed) {
      result.identical = false;
      result.record = i;
      result.tick = r.tick;
      result.field = field;
      result.recorded = std::move(recorded);
      result.replayed = std::move(replayed);
    };
    if (r.flags & kFreshCore) {
      core = Core(dump.config);
      const bool resumed = core.resume_grasp(r.in, r.held_targets);
      if (resumed != ((r.flags & kResumed) != 0)) {
        differ("resume_grasp", (r.flags & kResumed) ? "1" : "0", resumed ? "1" : "0");
        return result;
      }
    }
    const Outputs out = core.step(r.in);
    ++result.steps;
    std::string recorded, replayed;
    if (const char* field = first_difference(r.out, out, recorded, replayed)) {
      differ(field, recorded, replayed);
      return result;
    }
  }
  return result;
}

}  // namespace sdh::daemon
