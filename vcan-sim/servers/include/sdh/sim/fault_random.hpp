// SPDX-License-Identifier: Apache-2.0
#pragma once
// A small seeded generator for fault injection: the same seed gives the same faults, so that a
// failing test can be rerun exactly. SplitMix64 (public domain, Steele, Lea and Flood 2014).

#include <cstdint>

namespace sdh::sim {

class FaultRandom {
 public:
  explicit FaultRandom(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

  /// True with probability `p` (0 never, 1 always).
  bool chance(double p) {
    if (p <= 0.0) return false;
    return static_cast<double>(next() >> 11) * 0x1.0p-53 < p;
  }

 private:
  std::uint64_t state_;
};

/// A time window [start_s, end_s) on the caller's clock; empty by default.
struct TimeWindow {
  double start_s = 0.0;
  double end_s = 0.0;
  bool contains(double t_s) const { return t_s >= start_s && t_s < end_s; }
};

}  // namespace sdh::sim
