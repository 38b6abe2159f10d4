// SPDX-License-Identifier: Apache-2.0
#pragma once
// The side-by-side table sdh-loop-latency prints: one column per histogram (the loop's wake-up
// latency, its loop time, cyclictest's latency), percentiles in µs, then the overrun counts and
// the real-time settings each measuring thread really ran with.

#include "proc_scheduling.hpp"

#include "sdh/rt/latency_histogram.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sdh::bench {

struct LatencyColumn {
  std::string title;
  const rt::LatencyHistogram* histogram = nullptr;  ///< null: not measured, every row reads "-"
  std::optional<std::uint64_t> overruns;            ///< the loop's only
  std::optional<std::uint64_t> skipped_periods;
  std::optional<ThreadSettings> settings;
};

/// Rows: count, p50, p99, p99.9 and max in µs, cycles beyond the histogram's bins, overruns,
/// skipped periods, SCHED_FIFO, mlockall, CPUs. Ends with a newline.
std::string format_latency_table(const std::vector<LatencyColumn>& columns);

}  // namespace sdh::bench
