// SPDX-License-Identifier: Apache-2.0
#pragma once
// A latency histogram in preallocated bins, as cyclictest keeps them: 1 µs bins up to a limit,
// everything beyond in an overflow bin, and the exact maximum. Recording is O(1) and never
// allocates; percentiles are read by a non-real-time thread from a copy.

#include <array>
#include <cstdint>

namespace sdh::rt {

class LatencyHistogram {
 public:
  static constexpr int kBins = 10'000;  ///< 0–9,999 µs in 1 µs bins; beyond: overflow

  void record(std::int64_t latency_ns) {
    if (latency_ns < 0) latency_ns = 0;
    const std::int64_t us = latency_ns / 1000;
    if (us < kBins) {
      ++bins_[static_cast<std::size_t>(us)];
    } else {
      ++overflow_;
    }
    ++count_;
    if (latency_ns > max_ns_) max_ns_ = latency_ns;
    sum_ns_ += latency_ns;
  }

  std::uint64_t count() const { return count_; }
  std::uint64_t overflow() const { return overflow_; }
  std::int64_t max_ns() const { return max_ns_; }
  double mean_ns() const { return count_ ? static_cast<double>(sum_ns_) / static_cast<double>(count_) : 0.0; }

  /// The upper edge, in µs, of the bin holding the `fraction` quantile (0.5 = median); the
  /// exact maximum for fraction 1 or when the quantile falls in the overflow bin.
  double percentile_us(double fraction) const;

  void reset() { *this = LatencyHistogram{}; }

 private:
  std::array<std::uint32_t, kBins> bins_{};
  std::uint64_t overflow_ = 0;
  std::uint64_t count_ = 0;
  std::int64_t max_ns_ = 0;
  std::int64_t sum_ns_ = 0;
};

}  // namespace sdh::rt
