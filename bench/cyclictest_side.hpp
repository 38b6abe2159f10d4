// SPDX-License-Identifier: Apache-2.0
#pragma once
// cyclictest beside the loop: started with the loop's period, priority, duration and CPU,
// checked in /proc once its measuring thread runs, and its histogram read back when it ends.
// Whatever goes wrong (not installed, no priority, killed, unreadable output) ends in a
// problem() naming the cause; the loop's own figures never depend on it.

#include "child_process.hpp"
#include "cyclictest_histogram.hpp"
#include "loop_latency_options.hpp"
#include "proc_scheduling.hpp"

#include <memory>
#include <optional>
#include <string>

namespace sdh::bench {

class CyclictestSide {
 public:
  /// Starts cyclictest. Call it before the calling thread changes its scheduling or affinity:
  /// the child would inherit them.
  explicit CyclictestSide(const LoopLatencyOptions& options);

  /// Waits until cyclictest's measuring thread runs (under SCHED_FIFO, unless the mode is
  /// ignore), or cyclictest has ended, or `timeout_ms` passed; notes how that thread runs.
  void wait_until_measuring(int timeout_ms);

  /// Ends cyclictest: at once when `early` (SIGINT, on which it prints its histogram), otherwise
  /// when its duration is over, killing it after `timeout_ms`; then reads its histogram.
  void finish(bool early, int timeout_ms);

  /// Null until finish(), and when there is a problem.
  const CyclictestHistogram* histogram() const { return histogram_.get(); }
  /// How its measuring thread ran; nothing when it was never seen running.
  const std::optional<ThreadSettings>& settings() const { return settings_; }
  /// Empty when cyclictest measured and its output was read.
  const std::string& problem() const { return problem_; }

 private:
  LoopLatencyOptions options_;
  std::optional<CapturedChild> child_;
  std::optional<ThreadSettings> settings_;
  std::unique_ptr<CyclictestHistogram> histogram_;
  std::string problem_;
};

}  // namespace sdh::bench
