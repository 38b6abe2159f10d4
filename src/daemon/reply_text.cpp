// SPDX-License-Identifier: Apache-2.0
#include "reply_text.hpp"

#include "sdh/geometry.hpp"
#include "sdh/link/sdh2_commands.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <string_view>

namespace sdh::daemon {

namespace {

std::string err(CommandError code, std::string_view message) {
  std::string s = "err ";
  s += std::to_string(static_cast<int>(code));
  s += ' ';
  s += message;
  s += '\n';
  return s;
}

std::string format(const char* pattern, double value) {
  std::array<char, 48> buffer{};
  std::snprintf(buffer.data(), buffer.size(), pattern, value);
  return buffer.data();
}

}  // namespace

std::string fault_names(FaultSet faults) {
  std::array<char, 128> names{};
  faults.write_names(names);
  return names.data();
}

std::string fault_causes(FaultSet faults) {
  std::string text;
  for (const Fault fault : kAllFaults) {
    if (!faults.has(fault)) continue;
    if (!text.empty()) text += ", ";
    text += std::string(to_string(fault)) + " (" + cause_of(fault) + ")";
  }
  return text;
}

std::string parse_error_reply(const ParseResult& parsed) {
  switch (parsed.error) {
    case CommandError::unknown_command:
      return err(parsed.error, "unknown command '" + std::string(parsed.offending) + "'; try help");
    case CommandError::bad_argument:
      return err(parsed.error, "bad argument '" + std::string(parsed.offending) + "'; cw and ccw take 1-" +
                                   std::to_string(kMaxStepsPerCommand) + " steps, status takes --json");
    case CommandError::line_too_long:
      return err(parsed.error, "line longer than " + std::to_string(kMaxLineBytes) + " bytes, ignored");
    default: return err(parsed.error, to_string(parsed.error));
  }
}

std::string operator_reply(const OperatorReply& r) {
  const std::string verb = to_string(r.verb);
  if (r.ok) {
    switch (r.verb) {
      case Verb::cw:
      case Verb::ccw:
        return "ok " + verb + " " + std::to_string(r.steps) + " queued=" + std::to_string(r.queued) + "\n";
      case Verb::stop: return "ok stop cancelled=" + std::to_string(r.cancelled) + "\n";
      // Answered at once, before the base's turn of up to 4.5 s: what happens first is said.
      default: return "ok " + verb + (r.axes_first ? " axes=powering" : "") + "\n";
    }
  }
  switch (r.error) {
    case CommandError::faulted: {
      std::string message = verb + " refused while faulted: " + fault_names(r.faults);
      if (r.faults.has(Fault::hand_error)) {
        message += " (the hand answered " + std::string(sdh2::to_string(r.hand_error.command)) + " with E" +
                   std::to_string(static_cast<int>(r.hand_error.code)) + " " + sdh2::to_string(r.hand_error.code) + ")";
      }
      // Opening is never what is refused while the joint link carries targets (ControlTick).
      const char* release = r.verb == Verb::open ? "; the joint link cannot carry targets now"
                                                 : "; open lets go while the joint link carries targets";
      return err(r.error, message + release + "; clear once the cause is gone");
    }
    case CommandError::queue_full:
      return err(r.error, verb + " " + std::to_string(r.steps) + " does not fit: " + std::to_string(r.queued) +
                              " steps waiting, " + std::to_string(r.max_queued) + " at most");
    case CommandError::refused: return err(r.error, verb + " refused: " + to_string(r.refusal));
    case CommandError::fault_persists: return err(r.error, "still present: " + fault_causes(r.faults));
    case CommandError::not_ready: return err(r.error, verb + " refused: the hand is not up yet");
    case CommandError::busy:
      if (r.verb == Verb::dump) return err(r.error, "dump not taken: the flight recorder is writing a dump; try again");
      return err(r.error, verb + ": " + to_string(r.error));
    default: return err(r.error, verb + ": " + to_string(r.error));
  }
}

std::string busy_reply(Verb verb) {
  return err(CommandError::busy,
             std::string(to_string(verb)) + " not taken: the control thread's queue is full; try again");
}

std::string not_allowed_reply(Verb verb, const std::string& why) {
  return err(CommandError::not_allowed, std::string(to_string(verb)) + " not allowed: " + why);
}

std::string help_reply() { return "ok close open cw [n] ccw [n] stop status [--json] watch clear dump help\n"; }

std::string watch_reply() { return "ok watch\n"; }

std::string status_reply(const Telemetry& t) {
  std::string s = "ok state=";
  s += to_string(t.state);
  s += t.grasp_established ? " grasped=yes" : " grasped=no";
  s += format(" phi_deg=%.3f", t.orientation_deg);
  s += format(" force_n=%.2f", t.pad_force_n[0]);
  s += format(",%.2f", t.pad_force_n[1]);
  s += " faults=" + fault_names(t.faults);
  s += " links=";
  s += to_string(t.joint_link);
  s += ',';
  s += to_string(t.tactile_link);
  s += " axes=";
  s += to_string(t.axes);
  s += " after_axes=";
  s += to_string(t.after_axes);
  s += " queued=" + std::to_string(t.queued_steps);
  s += '\n';
  return s;
}

std::string watch_line(const Telemetry& telemetry) {
  std::array<char, kMaxJsonBytes> buffer{};
  const std::size_t n = write_json_line(telemetry, buffer);
  return std::string(buffer.data(), n);
}

std::string status_json_reply(const Telemetry& t, const LoopReport& loop, const ServerCounters& server,
                              const OperatorLimits& limits) {
  std::string record = watch_line(t);
  // The watch record without its closing "}\n", then the two objects only status carries.
  record.resize(record.size() - 2);
  const auto field = [](const char* name, std::uint64_t value) {
    return std::string("\"") + name + "\":" + std::to_string(value);
  };
  const auto number = [](const char* name, double value) {
    return std::string("\"") + name + "\":" + format("%.1f", value);
  };
  std::string s = "ok " + record;
  s += ",\"loop\":{" + number("rate_hz", loop.rate_hz) + "," + field("cycles", loop.cycles) + "," +
       field("overruns", loop.overruns) + "," + field("skipped_periods", loop.skipped_periods) + ",\"wakeup_us\":{" +
       number("p50", loop.wakeup_p50_us) + "," + number("p99", loop.wakeup_p99_us) + "," +
       number("max", loop.wakeup_max_us) + "},\"loop_us\":{" + number("p50", loop.loop_p50_us) + "," +
       number("p99", loop.loop_p99_us) + "," + number("max", loop.loop_max_us) + "}}";
  s += ",\"counters\":{" + field("joint_exchanges", loop.joint_link.exchanges) + "," +
       field("joint_readings", loop.joint_link.readings) + "," +
       field("joint_target_writes", loop.joint_link.target_writes) + "," +
       field("joint_bringups", loop.joint_link.bringups) + "," +
       field("joint_hand_errors", loop.joint_link.hand_errors) + "," +
       field("joint_failed_requests", loop.joint_link.failed_requests) + "," +
       field("joint_implausible_durations", loop.joint_link.implausible_durations) + "," +
       field("joint_retries", loop.joint_retries) + "," + field("joint_timeouts", loop.joint_timeouts) + "," +
       field("joint_crc_errors", loop.joint_crc_errors) + "," + field("joint_crc_refusals", loop.joint_crc_refusals) +
       "," + field("joint_refusals_asked_again", loop.joint_refusals_asked_again) + "," +
       field("joint_refusals_not_repeated", loop.joint_refusals_not_repeated) + "," +
       field("joint_readings_rejected", loop.joint_readings_rejected) + "," +
       field("tactile_frames", loop.tactile_frames) + "," +
       field("tactile_invalid_frames", loop.tactile_invalid_frames) + "," +
       field("tactile_restarts", loop.tactile_restarts) + "," +
       field("tactile_threshold_refusals", loop.tactile_threshold_refusals) + "," +
       field("tactile_frames_repeated", loop.tactile_frames_repeated) + "," +
       field("tactile_frames_rejected", loop.tactile_frames_rejected) + "," +
       field("telemetry_dropped", loop.telemetry_dropped) + "," + field("connections", server.connections) + "," +
       field("clients", server.clients) + "," + field("lines", server.lines) + "," +
       field("bad_lines", server.bad_lines) + "," + field("busy", server.busy) + "," +
       field("watch_lines_dropped", server.watch_lines_dropped) + "," +
       field("slow_clients_dropped", server.slow_clients_dropped) + "," +
       field("refused_connections", server.refused_connections) + "," +
       field("idle_clients_dropped", server.idle_clients_dropped) + "," +
       field("control_slot_connections", server.control_slot_connections) + "," +
       field("control_slot_evictions", server.control_slot_evictions) + "," + field("not_allowed", server.not_allowed) +
       "," + field("accepts_delayed", server.accepts_delayed) + "," +
       field("log_lines_suppressed", server.log_lines_suppressed) + "," + field("socket_wakeups", server.wakeups) + "}";
  const ManipulationParams& p = limits.params;
  const auto limit = [](const char* name, double value) {
    return std::string("\"") + name + "\":" + format("%g", value);
  };
  s += ",\"limits\":{" + limit("turn_step_deg", rad_to_deg(p.turn_step_rad)) + "," +
       limit("friction_coefficient", p.friction_coefficient) + "," + limit("max_squeeze_mm", p.max_squeeze_mm) + "," +
       limit("max_grip_force_n", p.max_grip_force_n) + "," + limit("max_input_age_s", p.max_input_age_s) + "," +
       field("max_queued_steps", static_cast<std::uint64_t>(std::max(limits.max_queued_steps, 0))) + "}";
  s += loop.resumed_grasp ? ",\"resumed_grasp\":true}\n" : ",\"resumed_grasp\":false}\n";
  return s;
}

}  // namespace sdh::daemon
