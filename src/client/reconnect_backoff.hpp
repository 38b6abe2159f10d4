// SPDX-License-Identifier: Apache-2.0
#pragma once
// How long the interactive client waits before its next attempt to reach a daemon that is not
// there: short at first, so a restarted daemon is picked up at once, then doubling up to a
// ceiling, so a stopped one is not hammered.

namespace sdh::client {

class ReconnectBackoff {
 public:
  struct Timing {
    double first_s = 0.1;
    double max_s = 2.0;
  };
  ReconnectBackoff() : ReconnectBackoff(Timing{}) {}
  explicit ReconnectBackoff(Timing timing) : timing_(timing), next_s_(timing.first_s) {}

  /// The wait after a failed attempt; each failure doubles the next one, up to max_s.
  double after_failure_s();
  /// A connection succeeded: the next failure waits first_s again.
  void reset() { next_s_ = timing_.first_s; }

 private:
  Timing timing_;
  double next_s_;
};

}  // namespace sdh::client
