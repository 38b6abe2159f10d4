// SPDX-License-Identifier: Apache-2.0
#pragma once
// cyclictest's histogram output (`cyclictest -q -h US`, one thread) read back into the loop's
// own LatencyHistogram, so that both are summarised by the same code:
//
//   # /dev/cpu_dma_latency set to 0us      comments cyclictest adds are skipped
//   # Histogram
//   000034 000004                          bin (µs, truncated) and count, for every bin below US
//   ...
//   # Total: 000000196                     cycles in the bins
//   # Min Latencies: 00034
//   # Avg Latencies: 00067
//   # Max Latencies: 01675                 exact, over every cycle
//   # Histogram Overflows: 00004           cycles of US µs or more
//   # Histogram Overflow at cycle number:
//   # Thread 0: 00011 00053 00058 00188

#include "sdh/rt/latency_histogram.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace sdh::bench {

struct CyclictestHistogram {
  /// Every cycle: those in the bins at their bin, overflows at the maximum (their only known
  /// bound). Percentiles then read as the loop's do: the bin's upper edge in µs.
  rt::LatencyHistogram latency;
  std::uint64_t in_bins = 0;    ///< "# Total"
  std::uint64_t overflows = 0;  ///< "# Histogram Overflows"
  std::int64_t bins = 0;        ///< bins printed: cyclictest's -h
  std::int64_t min_us = 0;
  std::int64_t avg_us = 0;
  std::int64_t max_us = 0;
};

struct CyclictestParse {
  std::unique_ptr<CyclictestHistogram> histogram;  ///< null on an error (it is 40 kB)
  std::string error;  ///< the line number and what was wrong with it, when there is no histogram
};

/// Reads the whole of cyclictest's standard output. Anything that is not a comment, a bin line
/// or one of the five summary lines is an error, as are more than one thread's columns, bins
/// out of order or beyond LatencyHistogram::kBins, and summaries that contradict the bins.
CyclictestParse parse_cyclictest_histogram(std::string_view output);

}  // namespace sdh::bench
