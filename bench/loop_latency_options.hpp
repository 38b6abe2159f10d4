// SPDX-License-Identifier: Apache-2.0
#pragma once
// The sdh-loop-latency command line, and the cyclictest command line that mirrors it: the same
// period, priority, duration and CPU, so that both measure the same thing side by side.
// Parsing only; nothing is started here.

#include "sdh/rt/realtime_setup.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sdh::bench {

struct LoopLatencyOptions {
  double rate_hz = 100.0;  ///< the daemon's default loop rate
  int priority = 80;       ///< SCHED_FIFO priority of both measuring threads, 1–99
  int cpu = -1;            ///< pin both measuring threads to this CPU; -1: leave them free
  int seconds = 30;        ///< whole seconds: cyclictest's -D takes no fraction
  rt::RealtimeMode realtime = rt::RealtimeMode::warn;
};

/// The loop's period: 1 / rate rounded to whole µs, the resolution of cyclictest's -i, so that
/// both run exactly the same period.
std::int64_t period_us(const LoopLatencyOptions& options);

struct ParsedLoopLatencyOptions {
  std::optional<LoopLatencyOptions> options;  ///< absent on an error or --help
  std::string error;                          ///< empty with --help
};

/// `args` without the program name.
ParsedLoopLatencyOptions parse_loop_latency_options(const std::vector<std::string>& args);

extern const char* const kLoopLatencyUsage;

/// cyclictest's argv, program name first: one thread with the same period, duration and CPU;
/// with the same SCHED_FIFO priority and mlockall unless the real-time mode is ignore (then
/// SCHED_OTHER, as our loop stays); quiet, with a histogram of `histogram_bins` 1 µs bins.
std::vector<std::string> cyclictest_command(const LoopLatencyOptions& options, int histogram_bins);

}  // namespace sdh::bench
