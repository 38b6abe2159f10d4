// SPDX-License-Identifier: Apache-2.0
#include "turn_queue.hpp"

#include <algorithm>

namespace sdh::daemon {

TurnQueue::TurnQueue(int max_steps) : max_steps_(std::clamp(max_steps, 1, kMaxQueuedStepsLimit)) {}

bool TurnQueue::push(Command direction, int steps) {
  if (direction != Command::turn_cw && direction != Command::turn_ccw) return false;
  if (steps < 1 || steps > max_steps_ - steps_) return false;
  if (count_ > 0) {
    Run& last = runs_[(head_ + count_ - 1) % runs_.size()];
    if (last.direction == direction) {
      last.steps += steps;
      steps_ += steps;
      return true;
    }
  }
  runs_[(head_ + count_) % runs_.size()] = Run{direction, steps};
  ++count_;
  steps_ += steps;
  return true;
}

std::optional<Command> TurnQueue::pop() {
  if (count_ == 0) return std::nullopt;
  Run& first = runs_[head_];
  const Command direction = first.direction;
  --steps_;
  if (--first.steps == 0) {
    head_ = (head_ + 1) % runs_.size();
    --count_;
  }
  return direction;
}

int TurnQueue::cancel() {
  const int cancelled = steps_;
  head_ = 0;
  count_ = 0;
  steps_ = 0;
  return cancelled;
}

}  // namespace sdh::daemon
