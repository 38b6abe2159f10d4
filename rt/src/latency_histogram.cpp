// SPDX-License-Identifier: Apache-2.0
#include "sdh/rt/latency_histogram.hpp"

#include <cmath>

namespace sdh::rt {

double LatencyHistogram::percentile_us(double fraction) const {
  if (count_ == 0) return 0.0;
  if (fraction >= 1.0) return static_cast<double>(max_ns_) / 1000.0;
  const auto rank = static_cast<std::uint64_t>(std::ceil(fraction * static_cast<double>(count_)));
  std::uint64_t seen = 0;
  for (int us = 0; us < kBins; ++us) {
    seen += bins_[static_cast<std::size_t>(us)];
    if (seen >= rank && seen > 0) return us + 1.0;
  }
  return static_cast<double>(max_ns_) / 1000.0;
}

}  // namespace sdh::rt
