// SPDX-License-Identifier: Apache-2.0
#pragma once
// What crosses between the control thread and the socket thread: operator requests in, their
// replies and a periodic loop report out. All trivially copyable, for the SPSC queues; the
// socket thread turns replies into text (reply_text.hpp).

#include "command_line.hpp"
#include "faults.hpp"
#include "joint_link.hpp"
#include "link_phase.hpp"
#include "tactile_frame_gate.hpp"
#include "telemetry.hpp"

#include "sdh/codes.hpp"
#include "sdh/rt/spsc_queue.hpp"

#include <cstdint>

namespace sdh::daemon {

/// A command the control thread decides: close, open, cw, ccw, stop, clear.
struct OperatorRequest {
  std::uint64_t id = 0;  ///< the socket thread's, handed back with the reply
  Verb verb = Verb::stop;
  int steps = 1;  ///< cw and ccw
};

struct OperatorReply {
  std::uint64_t id = 0;
  Verb verb = Verb::stop;
  bool ok = true;
  CommandError error = CommandError::refused;  ///< when not ok
  Refusal refusal = Refusal::none;             ///< refused: the core's reason
  FaultSet faults{};                           ///< faulted: those latched; fault_persists: those still present
  int steps = 0;                               ///< cw/ccw: steps queued by this command
  int queued = 0;                              ///< cw/ccw: steps waiting now; queue_full: waiting before
  int max_queued = 0;                          ///< queue_full: the bound
  int cancelled = 0;                           ///< stop: steps dropped
  /// close/open taken with the axes off: it runs once they are powered and the base turned.
  bool axes_first = false;
  HandError hand_error{};  ///< the last refusal of the firmware (named with hand_error)
};

/// Summary of the loop and the links, made by the control thread a few times a second.
struct LoopReport {
  double rate_hz = 0.0;
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;
  std::uint64_t skipped_periods = 0;
  double wakeup_p50_us = 0.0, wakeup_p99_us = 0.0, wakeup_max_us = 0.0;
  double loop_p50_us = 0.0, loop_p99_us = 0.0, loop_max_us = 0.0;
  std::uint64_t telemetry_dropped = 0;  ///< records the socket thread had no room for
  JointLinkCounters joint_link{};
  std::uint64_t joint_retries = 0;
  std::uint64_t joint_timeouts = 0;
  /// On RS-232: binary replies whose CRC16 did not match, dropped unread (the last one's CRC as
  /// carried and as its bytes give it), and requests the hand said it got with a bad CRC.
  std::uint64_t joint_crc_errors = 0;
  std::uint16_t joint_last_bad_crc_carried = 0;
  std::uint16_t joint_last_bad_crc_computed = 0;
  std::uint64_t joint_crc_refusals = 0;
  /// Refusals no CRC vouched for, asked once more (sdh2::Exchange), and those not repeated then.
  std::uint64_t joint_refusals_asked_again = 0;
  std::uint64_t joint_refusals_not_repeated = 0;
  /// Joint readings not believed (JointReadingGate), and the latest of them.
  std::uint64_t joint_readings_rejected = 0;
  RejectedReading joint_last_rejected{};
  std::uint64_t tactile_frames = 0;
  std::uint64_t tactile_invalid_frames = 0;
  std::uint64_t tactile_restarts = 0;
  /// Threshold writes the tactile controller refused: its frames come at its own thresholds,
  /// longer than the line's budget assumes.
  std::uint64_t tactile_threshold_refusals = 0;
  /// Tactile frames with the last believed one's timestamp (skipped), those not believed
  /// (TactileFrameGate), and the latest of these.
  std::uint64_t tactile_frames_repeated = 0;
  std::uint64_t tactile_frames_rejected = 0;
  RejectedFrame tactile_last_rejected{};
  HandError last_hand_error{};
  bool resumed_grasp = false;  ///< the first readings showed a grasp held from before a restart
};

// Capacities: requests come from people and scripts, a few per tick at most; telemetry leaves one
// record per tick and the socket thread drains it every few milliseconds, so a second's worth at
// 100 Hz outlasts any hiccup of that thread.
using RequestQueue = rt::SpscQueue<OperatorRequest, 64>;
using ReplyQueue = rt::SpscQueue<OperatorReply, 64>;
using TelemetryQueue = rt::SpscQueue<Telemetry, 128>;
using ReportQueue = rt::SpscQueue<LoopReport, 4>;

/// The queues between the two threads, owned by the daemon.
struct ControlQueues {
  RequestQueue requests;
  ReplyQueue replies;
  TelemetryQueue telemetry;
  ReportQueue reports;
};

}  // namespace sdh::daemon
