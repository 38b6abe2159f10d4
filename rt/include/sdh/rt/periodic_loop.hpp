// SPDX-License-Identifier: Apache-2.0
#pragma once
// A fixed-rate loop on CLOCK_MONOTONIC absolute deadlines (clock_nanosleep TIMER_ABSTIME), as
// cyclictest measures it: the body runs once per period; how late each wake-up was and how long
// each body took go into their own histograms.
//
// Overrun policy: a body that runs past the next deadline is counted as an overrun and the loop
// moves on to the first deadline still in the future, counting the periods it skipped. It never
// runs the body several times back to back to catch up: a control tick is only worth running on
// fresh readings, and a burst of late ticks would flood the hand's bus.

#include "sdh/rt/latency_histogram.hpp"

#include <atomic>
#include <cstdint>
#include <ctime>

namespace sdh::rt {

std::int64_t monotonic_ns();

struct LoopStats {
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;         ///< bodies that ended after the next deadline
  std::uint64_t skipped_periods = 0;  ///< deadlines passed over because of overruns
  LatencyHistogram wakeup_latency;    ///< how late the thread woke after each deadline
  LatencyHistogram loop_time;         ///< how long each body ran
};

class PeriodicLoop {
 public:
  explicit PeriodicLoop(std::int64_t period_ns) : period_ns_(period_ns) {}

  /// Runs `body(cycle_start_ns)` once per period until `stop` is set (checked each period).
  /// Everything here is allocation-free; the body must be too.
  template <class Body>
  void run(Body&& body, const std::atomic<bool>& stop) {
    std::int64_t deadline = monotonic_ns() + period_ns_;
    while (!stop.load(std::memory_order_relaxed)) {
      sleep_until(deadline);
      const std::int64_t woke = monotonic_ns();
      body(woke);
      const std::int64_t done = monotonic_ns();
      record(deadline, woke, done);
      deadline = next_deadline(deadline, done);
    }
  }

  /// The deadline after `deadline` once the body finished at `now_ns`, following the overrun
  /// policy above; updates the overrun counters.
  std::int64_t next_deadline(std::int64_t deadline, std::int64_t now_ns);

  /// One cycle due at `deadline_ns` that woke at `woke_ns` and ended at `done_ns`, into the
  /// statistics: what run() does each period, and what a slower rate kept on the wake-ups of a
  /// faster loop does for its own cycles, with next_deadline() for its deadlines.
  void record(std::int64_t deadline_ns, std::int64_t woke_ns, std::int64_t done_ns) {
    stats_.wakeup_latency.record(woke_ns - deadline_ns);
    stats_.loop_time.record(done_ns - woke_ns);
    ++stats_.cycles;
  }

  std::int64_t period_ns() const { return period_ns_; }
  /// Only for the thread running the loop, or after it has stopped.
  const LoopStats& stats() const { return stats_; }

 private:
  static void sleep_until(std::int64_t deadline_ns);

  std::int64_t period_ns_;
  LoopStats stats_{};
};

}  // namespace sdh::rt
