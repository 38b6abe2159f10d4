// SPDX-License-Identifier: Apache-2.0
#pragma once
// Turn steps waiting for the core, in the order the operator asked for them: `cw 3` then `ccw 2`
// runs three clockwise steps, then two counter-clockwise ones. Bounded by a step count fixed at
// start-up; a burst that does not fit is refused whole rather than cut, so a client never has
// half its command carried out. Fixed storage, no allocation.

#include "sdh/codes.hpp"

#include <array>
#include <cstdint>
#include <optional>

namespace sdh::daemon {

/// The most steps the configuration may let wait (socket.max_queued_steps).
constexpr int kMaxQueuedStepsLimit = 1000;

class TurnQueue {
 public:
  /// `max_steps` in 1…kMaxQueuedStepsLimit.
  explicit TurnQueue(int max_steps);

  /// Queues `steps` turns of `direction` (turn_cw or turn_ccw); false, with nothing queued, when
  /// they would exceed the bound or the arguments are not a turn.
  bool push(Command direction, int steps);
  /// The next step's direction, removed from the queue.
  std::optional<Command> pop();
  /// Drops every waiting step; returns how many.
  int cancel();

  int steps() const { return steps_; }
  int max_steps() const { return max_steps_; }

 private:
  struct Run {
    Command direction = Command::none;
    int steps = 0;
  };
  // Neighbouring runs of one direction are merged, so there are never more runs than steps.
  std::array<Run, kMaxQueuedStepsLimit> runs_{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  int steps_ = 0;
  int max_steps_;
};

}  // namespace sdh::daemon
