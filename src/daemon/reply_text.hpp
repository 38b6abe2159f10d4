// SPDX-License-Identifier: Apache-2.0
#pragma once
// The text the command socket sends: `ok …` and `err CODE message` replies, the `status` line and
// its JSON form, exactly as README "The command socket" documents them. Runs on the socket
// thread, which may allocate; every reply ends with a newline.

#include "command_line.hpp"
#include "control_messages.hpp"
#include "telemetry.hpp"

#include "sdh/params.hpp"

#include <cstdint>
#include <string>

namespace sdh::daemon {

/// What the socket thread itself counts, for `status --json`.
struct ServerCounters {
  std::uint64_t connections = 0;               ///< accepted, ever
  std::uint64_t clients = 0;                   ///< connected now
  std::uint64_t lines = 0;                     ///< command lines read
  std::uint64_t bad_lines = 0;                 ///< answered with err 1, 2 or 3
  std::uint64_t busy = 0;                      ///< answered with err 9
  std::uint64_t watch_lines_dropped = 0;       ///< not sent to slow watchers
  std::uint64_t slow_clients_dropped = 0;      ///< idle with replies or watch lines not taken
  std::uint64_t refused_connections = 0;       ///< no slot: ordinary and control slots taken, each with a reply due
  std::uint64_t idle_clients_dropped = 0;      ///< disconnected at the idle timeout
  std::uint64_t control_slot_connections = 0;  ///< taken into a control slot, every client slot taken
  std::uint64_t control_slot_evictions = 0;    ///< control-slot connections dropped for a newer one
  std::uint64_t not_allowed = 0;               ///< answered with err 10
  std::uint64_t accepts_delayed = 0;           ///< times connections were left waiting by the accept rate
  std::uint64_t log_lines_suppressed = 0;      ///< per-connection journal lines summed up instead
  std::uint64_t wakeups = 0;                   ///< the socket thread's polls: fewer with no client
};

/// The configured limits an operator works within, for `status --json`'s "limits": the view shows
/// them beside the live values, and a client judges a reading stale by the age the core does.
struct OperatorLimits {
  ManipulationParams params{};
  int max_queued_steps = 50;  ///< socket.max_queued_steps
};

/// "tactile_stale,bus_off", or "none".
std::string fault_names(FaultSet faults);
/// "name (what makes it present), ...": what `clear` found still there.
std::string fault_causes(FaultSet faults);
/// `err CODE message` for a line the parser refused.
std::string parse_error_reply(const ParseResult& parsed);
/// The reply to a request the control thread decided.
std::string operator_reply(const OperatorReply& reply);
/// `err 9 …`: the queue to the control thread was full.
std::string busy_reply(Verb verb);
/// `err 10 VERB not allowed: WHY`: a read-only connection, or one in a control slot.
std::string not_allowed_reply(Verb verb, const std::string& why);
std::string help_reply();
std::string watch_reply();
/// `ok state=… grasped=… phi_deg=… force_n=F1,F2 faults=… links=J,T queued=Q`
std::string status_reply(const Telemetry& telemetry);
/// `ok {…}`: the watch record, then "loop", "counters" and "limits".
std::string status_json_reply(const Telemetry& telemetry, const LoopReport& loop, const ServerCounters& server,
                              const OperatorLimits& limits);
/// The watch record as a JSON line.
std::string watch_line(const Telemetry& telemetry);

}  // namespace sdh::daemon
