// SPDX-License-Identifier: Apache-2.0
#pragma once
// The time the channels' retry backoff is measured on: CLOCK_MONOTONIC, which no change of the
// wall clock moves, in seconds. Private to the transports.

#include <ctime>

namespace sdh::link {

inline double monotonic_s() {
  timespec t{};
  ::clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

}  // namespace sdh::link
