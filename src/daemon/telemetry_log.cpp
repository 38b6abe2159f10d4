// SPDX-License-Identifier: Apache-2.0
#include "telemetry_log.hpp"

#include "journal_log.hpp"
#include "reply_text.hpp"

#include <cstdio>
#include <cstring>
#include <utility>

namespace sdh::daemon {

TelemetryLog::TelemetryLog(const std::string& joints, const std::string& tactile, double silent_link_report_s)
    : silent_link_report_s_(silent_link_report_s),
      joint_link_{"joint link",
                  "the joint controller on " + joints,
                  {LogEvent::joint_link_up, LogEvent::joint_link_lost, LogEvent::joint_link_silent}},
      tactile_link_{"tactile link",
                    "the tactile controller on " + tactile,
                    {LogEvent::tactile_link_up, LogEvent::tactile_link_lost, LogEvent::tactile_link_silent}} {}

void TelemetryLog::update(const Telemetry& t) {
  watch_link(joint_link_, t.joint_link, t.joint_link_errno, t.time_s);
  watch_link(tactile_link_, t.tactile_link, t.tactile_link_errno, t.time_s);
  for (const Fault fault : kAllFaults) {
    const bool latched = t.faults.has(fault);
    if (latched == faults_.has(fault)) continue;
    const std::string code = std::to_string(static_cast<int>(fault));
    journal_log(latched ? LogEvent::fault_latched : LogEvent::fault_cleared,
                std::string(latched ? "fault latched: " : "fault cleared: ") + to_string(fault),
                {{"FAULT", to_string(fault)}, {"FAULT_CODE", code}});
  }
  faults_ = t.faults;
  log_after_axes(t);
  log_event(t);
}

void TelemetryLog::log_after_axes(const Telemetry& t) {
  if (t.after_axes == after_axes_) return;
  const std::string was = to_string(after_axes_);
  after_axes_ = t.after_axes;
  if (t.after_axes != Command::none) {
    journal_log(LogEvent::axes_preparing, std::string(to_string(t.after_axes)) +
                                              " taken with the axes off: powering them and turning the base to the "
                                              "opposed posture first");
    return;
  }
  // The record that no longer has it says why: the control thread drops it for a fault or a
  // lost link, both in the same record; otherwise it ran, or a stop dropped it.
  if (t.axes == AxesState::ready && t.faults.empty()) {
    journal_log(LogEvent::axes_ready, "axes powered and opposed; " + was + " goes ahead");
  } else if (!t.faults.empty()) {
    journal_log(LogEvent::axes_command_dropped,
                was + " dropped: " + fault_names(t.faults) + " latched while the axes were prepared");
  } else if (t.joint_link != LinkPhase::up) {
    journal_log(LogEvent::axes_command_dropped, was + " dropped: the joint link was lost while the axes were prepared");
  } else {
    journal_log(LogEvent::axes_command_stopped,
                was + " dropped by stop; the axes' power-on and the base's turn under way finish");
  }
}

void TelemetryLog::watch_link(LinkWatch& link, LinkPhase phase, int last_errno, double now_s) const {
  // Down, the transport's own reason (no such device, refused, timed out) says where to look.
  const auto state = [&] {
    const std::string reason = last_errno != 0 ? std::string(" (") + std::strerror(last_errno) + ")" : "";
    return phase == LinkPhase::down ? " is not connected" + reason : " does not answer";
  };
  if (phase == LinkPhase::up) {
    // Each time it comes up: at start, after a loss, after a silence (said so already).
    if (!link.up) {
      journal_log(link.events.up,
                  link.silence.said ? link.what + " answers again" : link.name + " up: " + link.what + " answers");
    }
    link.up = true;
    link.silence = Silence{};
    return;
  }
  if (link.up) {
    link.up = false;
    journal_log(link.events.lost, link.name + " lost: " + link.what + state() + "; trying again");
  }
  // A link that stays down or in bring-up is worth one clear line: the hand may be off.
  Silence& silence = link.silence;
  if (silence.since_s < 0.0) silence.since_s = now_s;
  if (!silence.said && now_s - silence.since_s > silent_link_report_s_) {
    silence.said = true;
    journal_log(link.events.silent,
                link.what + state() + "; still trying. Is the hand powered, and the link's address right?");
  }
}

void TelemetryLog::log_event(const Telemetry& t) {
  char forces[96];
  std::snprintf(forces, sizeof forces, "pad forces %.2f N and %.2f N, orientation %.2f deg", t.pad_force_n[0],
                t.pad_force_n[1], t.orientation_deg);
  const std::string where = std::string(" (") + forces + ")";
  const LogField event{"EVENT", to_string(t.event)};
  switch (t.event) {
    case Event::grasped: return journal_log(LogEvent::grasped, "grasped the object" + where, {event});
    case Event::nothing_grasped:
      return journal_log(LogEvent::nothing_grasped, "closed without touching an object; opening", {event});
    case Event::close_timeout:
      return journal_log(LogEvent::close_timeout, "close found no grasp in time; opening" + where, {event});
    case Event::object_lost:
      return journal_log(LogEvent::object_lost, "object lost: the pads no longer feel it; holding still" + where,
                         {event});
    case Event::opened: return journal_log(LogEvent::opened, "opened", {event});
    case Event::move_timeout:
      return journal_log(LogEvent::move_timeout, "a motion did not settle in time" + where, {event});
    case Event::turn_refused:
      return journal_log(LogEvent::turn_refused, std::string("turn refused: ") + to_string(t.refusal) + where,
                         {event, {"REFUSAL", to_string(t.refusal)}});
    case Event::slip: {
      char evidence[160];
      std::snprintf(evidence, sizeof evidence,
                    "object slipped (%s): pad %d moved %.1f mm at %.1f mm/s, grasp force fell %.2f N",
                    to_string(t.slip.kind), t.slip.pad, t.slip.distance_mm, t.slip.speed_mm_s, t.slip.force_drop_n);
      return journal_log(LogEvent::slip, evidence + where, {event, {"SLIP", to_string(t.slip.kind)}});
    }
    case Event::none:
    case Event::move_done:
    case Event::force_adjusted:
    case Event::turn_started: return;
  }
}

}  // namespace sdh::daemon
