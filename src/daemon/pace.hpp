// SPDX-License-Identifier: Apache-2.0
#pragma once
// How long a turn step takes on its way through the daemon and the hand, stage by stage: when
// the core took it, planned it, when its targets' `p` went on the line, when the hand answered
// its `m` (the move begins), when that move ends by the duration `m` answered, when the first
// tactile frame after the end arrived, and when the core was ready for the next step (back in
// S_grasp: the settle window over). Each stage's time is the daemon's monotonic clock, as in the
// telemetry's time_s; `scripts/pace` turns a session's telemetry into the breakdown. Trivially
// copyable (it travels in the telemetry record), allocation-free.

#include "sdh/codes.hpp"

#include <cstdint>
#include <limits>

namespace sdh::daemon {

/// The stages of one turn step; NaN for a stage not reached (yet), which the JSON line writes as
/// null. A refused step is planned and ready at once, with nothing sent.
struct StepPace {
  static constexpr double kNotYet = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t step = 0;  ///< turn steps the core has taken since start; 0: none yet
  bool refused = false;
  double taken_s = kNotYet;     ///< the core took the step's command (its press, or the turn queue)
  double planned_s = kNotYet;   ///< the core planned it (turn_started) or refused it
  double sent_s = kNotYet;      ///< its targets' `p` handed to the joint link's channel
  double answered_s = kNotYet;  ///< `m` answered: the hand has the targets and moves
  double move_end_s = kNotYet;  ///< answered_s plus the duration `m` answered
  double frame_s = kNotYet;     ///< the first tactile frame that arrived after the move's end
  double ready_s = kNotYet;     ///< the core back in S_grasp, ready for the next step
};

/// How far the core's targets have come on their way to the hand, on the caller's clock: each
/// JointLink::set_targets() is a generation, numbered from 1; the newest generation whose `p`
/// went on the line, and the newest whose `m` was answered, with when the move it started ends.
/// A generation replaced in the mailbox before it went out is never sent: a later one is.
struct TargetsProgress {
  std::uint64_t set = 0;    ///< generations handed to JointLink::set_targets()
  std::uint64_t sent = 0;   ///< the generation of the last `p` of targets put on the line
  double sent_s = 0.0;      ///< when that `p` was handed to the channel
  std::uint64_t moved = 0;  ///< the generation of the last `m` the hand answered
  double moved_s = 0.0;     ///< when that reply arrived: the hand has the targets and moves
  double move_end_s = 0.0;  ///< when that move ends, by the duration `m` answered
};

/// What the tracker looks at each tick, gathered by the control tick.
struct PaceInputs {
  double now_s = 0.0;
  /// The core was handed a turn command this tick.
  bool turn_taken = false;
  /// The core's event and state after this tick's step.
  Event event = Event::none;
  bool in_grasp = false;
  /// The joint link's: which targets went on the line and which the hand moved to.
  TargetsProgress targets{};
  /// The newest tactile frame's arrival; negative before the first.
  double frame_s = -1.0;
};

/// Follows the latest turn step through its stages.
class PaceTracker {
 public:
  void update(const PaceInputs& in);
  const StepPace& latest() const { return pace_; }

 private:
  StepPace pace_{};
  std::uint64_t generation_ = 0;  ///< the step's targets' generation at the joint link; 0: none
};

}  // namespace sdh::daemon
