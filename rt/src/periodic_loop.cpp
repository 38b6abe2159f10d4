// SPDX-License-Identifier: Apache-2.0
#include "sdh/rt/periodic_loop.hpp"

#include <cerrno>

namespace sdh::rt {

std::int64_t monotonic_ns() {
  timespec t{};
  ::clock_gettime(CLOCK_MONOTONIC, &t);
  return std::int64_t{t.tv_sec} * 1'000'000'000 + t.tv_nsec;
}

void PeriodicLoop::sleep_until(std::int64_t deadline_ns) {
  const timespec t{static_cast<time_t>(deadline_ns / 1'000'000'000), static_cast<long>(deadline_ns % 1'000'000'000)};
  // Absolute deadlines do not drift, and a signal only makes us sleep again to the same point.
  while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &t, nullptr) == EINTR) {
  }
}

std::int64_t PeriodicLoop::next_deadline(std::int64_t deadline, std::int64_t now_ns) {
  std::int64_t next = deadline + period_ns_;
  if (next > now_ns) return next;
  ++stats_.overruns;
  const std::int64_t behind = (now_ns - next) / period_ns_ + 1;  // whole periods to skip
  stats_.skipped_periods += static_cast<std::uint64_t>(behind);
  return next + behind * period_ns_;
}

}  // namespace sdh::rt
