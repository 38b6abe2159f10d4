// SPDX-License-Identifier: Apache-2.0
#pragma once
// One control tick of sdh-teleopd, everything the real-time thread does: service both hand links,
// latch faults, take the operator's requests, run the core, hand its targets to the joint link,
// and publish telemetry. Allocation-free, lock-free and non-blocking after construction; all time
// comes in as an argument, so tests drive it in lockstep with the emulator.
//
// Policies (README "The command socket"):
// - Before both links have delivered their first readings the core is not stepped and motion
//   commands are answered `not_ready`.
// - A fault latches when its cause appears. While any is latched the core is not stepped and
//   targets not yet sent are dropped (the firmware holds the last ones: the object stays where
//   it is), waiting turn steps are dropped and motion commands are answered `faulted`; only
//   joint_limit alone lets `open` through, the one way back within the limits. `clear` removes
//   faults whose cause is gone and then starts a new core, which takes over a grasp the
//   firmware holds (its timers and targets froze with the fault, and the hand may have been
//   restarted meanwhile).
// - The core takes one command per tick: a close or open, or else the next waiting turn step once
//   the previous one has finished (state S_grasp). A turn the core refuses drops the steps still
//   waiting, since the next ones would meet the same limit; so does losing the object or opening.
// - On the first tick with fresh readings (and after each clear), a grasp the firmware still
//   holds is resumed (Core::resume_grasp).
// - Nothing moves before an operator asks: bring-up only reads the hand. A close or open that
//   finds the axes off (not powered, or the base not opposed) is answered at once, saying so, and
//   has the joint link power them and turn the base first; it reaches the core once they are
//   ready. Meanwhile requests behind it are answered as usual: a later close or open takes its
//   place, a stop drops it (the power-on and the base's turn under way finish, as a step in
//   motion does), and a fault latched or the joint link lost drops it too: nothing it asked for
//   happens after a clear or a reconnect unless asked again.
// - Every tick goes into the flight recorder's ring (flight_recorder.hpp) while it is not frozen:
//   the core's inputs and outputs, its links and faults. A fault latched, the object lost or a
//   `dump` request freezes it at the end of the tick, for the socket thread to write; a `dump`
//   while it is frozen is answered busy.

#include "config.hpp"
#include "control_messages.hpp"
#include "faults.hpp"
#include "flight_recorder.hpp"
#include "joint_link.hpp"
#include "pace.hpp"
#include "tactile_link.hpp"
#include "turn_queue.hpp"

#include "sdh/core.hpp"
#include "sdh/link/byte_channel.hpp"
#include "sdh/rt/periodic_loop.hpp"

#include <cstdint>
#include <optional>

namespace sdh::daemon {

/// One link as the tick sees it: its byte stream, whether its CAN controller is bus-off, and the
/// errno of the transport's last failure (0: none), for the operator's messages.
struct LinkIo {
  link::ByteChannel& channel;
  bool bus_off = false;
  int last_errno = 0;
};

/// How often the real-time thread serves the joint link between control ticks (ControlThread,
/// and the lockstep rig alike): an SDH2 answers in 3–6 ms, so a request that waited for the next
/// 10 ms tick would leave the line idle most of the time.
constexpr double kLinkServicePeriod_s = 0.001;

struct ControlCounters {
  std::uint64_t ticks = 0;
  std::uint64_t core_steps = 0;
  std::uint64_t requests = 0;
  std::uint64_t telemetry_dropped = 0;  ///< the telemetry queue was full
  std::uint64_t replies_dropped = 0;    ///< the reply queue was full: that client sees no answer
  std::uint64_t steps_cancelled = 0;    ///< waiting turn steps dropped by stop, faults, refusals
  std::uint64_t dumps_missed = 0;       ///< a dump was due while the recorder wrote the last one
};

class ControlTick {
 public:
  /// `config` must have passed load_config (or parse_config); `queues` must outlive the tick.
  ControlTick(const DaemonConfig& config, ControlQueues& queues);

  /// The loop whose statistics go into the reports; the same thread's, or null for none.
  void report_loop(const rt::LoopStats* stats) { loop_stats_ = stats; }

  void run(double now_s, LinkIo joints, LinkIo tactile);
  /// Between ticks, every kLinkServicePeriod_s: the joint link's replies taken and its next
  /// request put on the line, so that its exchanges follow one another as fast as the hand
  /// answers rather than one a tick. Nothing else: the core, the faults, the operator's requests
  /// and the tactile link wait for the tick. Allocation-free, non-blocking.
  void serve_links(double now_s, LinkIo joints, LinkIo tactile);

  const Core& core() const { return core_; }
  FaultSet faults() const { return faults_; }
  bool ready() const { return ready_; }
  bool resumed_grasp() const { return resumed_grasp_; }
  const JointLink& joint_link() const { return joint_link_; }
  const TactileLink& tactile_link() const { return tactile_link_; }
  const Telemetry& last_telemetry() const { return telemetry_; }
  /// The core's outputs of the last step it took.
  const Outputs& last_outputs() const { return last_out_; }
  const ControlCounters& counters() const { return counters_; }
  int queued_steps() const { return turns_.steps(); }
  /// The flight recorder's ring: the socket thread writes it out while it is frozen (and only
  /// then touches it; see flight_recorder.hpp).
  FlightRecorder& recorder() { return recorder_; }

 private:
  Inputs make_inputs(double now_s) const;
  /// The faults whose cause is present this tick; `hand_refused`: the firmware refused a request.
  FaultSet present_causes(double now_s, const LinkIo& joints, const LinkIo& tactile, bool hand_refused) const;
  void latch(FaultSet causes);
  /// A close or open for the core this tick, with the request to answer once the core has
  /// stepped; none when it was answered already, as it was taken with the axes off.
  struct CoreRequest {
    Command command = Command::none;
    std::optional<OperatorRequest> answer;
  };
  /// Answers what can be answered now; returns the close or open the core takes this tick.
  std::optional<CoreRequest> take_requests();
  /// A close or open taken with the axes off: answered now, run once they are ready.
  void accept_after_axes(const OperatorRequest& request, Command command);
  void answer_turn(const OperatorRequest& request);
  void answer_clear(const OperatorRequest& request);
  void reply(const OperatorReply& reply);
  OperatorReply reply_to(const OperatorRequest& request) const;
  void cancel_turns();
  /// Whether the core may step with `command`: no fault latched, or opening (asked for, or under
  /// way) while the joint link carries targets.
  bool may_step(Command command) const;
  /// The joint link is up, and neither silent nor on a controller in bus-off now.
  bool joint_link_carries() const;
  void publish(const Inputs& in, double now_s, const LinkIo& joints, const LinkIo& tactile);
  /// Follows the latest turn step through its stages; `turn_taken`: the core stepped with one.
  void track_pace(double now_s, bool turn_taken);
  /// This tick into the ring, then a freeze when a dump is due.
  void record(const Inputs& in, double now_s, const LinkIo& joints, const LinkIo& tactile, std::uint8_t flags,
              const OpposedJoints& held_targets);
  /// A dump is due at the end of this tick: the weightiest cause wins, a request rides along.
  void want_dump(DumpCause cause);
  void report(double now_s);

  DaemonConfig config_;
  ControlQueues& queues_;
  Core core_;
  JointLink joint_link_;
  TactileLink tactile_link_;
  TurnQueue turns_;
  const rt::LoopStats* loop_stats_ = nullptr;

  bool ready_ = false;
  bool fresh_core_ = true;  ///< the core has not stepped since it was made
  bool resumed_grasp_ = false;
  FaultSet faults_{};
  FaultSet causes_{};
  HandError last_hand_error_{};
  /// A close or open taken from the queue when the core already had a command this tick.
  std::optional<OperatorRequest> deferred_;
  /// The close or open taken (and answered) with the axes off, waiting while the joint link
  /// prepares them; none when nothing waits.
  Command after_axes_ = Command::none;

  Outputs last_out_{};
  PaceTracker pace_;
  Telemetry telemetry_{};
  FlightRecorder recorder_;
  bool recording_ = false;  ///< the ring took records at the start of this tick
  std::optional<DumpCause> dump_due_;
  std::optional<std::uint64_t> dump_request_;
  std::uint64_t ticks_since_report_ = 0;
  double last_report_s_ = 0.0;
  std::uint64_t last_report_exchanges_ = 0;
  double exchanges_per_s_ = 0.0;  ///< the joint link's, over the last report's interval
  ControlCounters counters_{};
};

}  // namespace sdh::daemon
