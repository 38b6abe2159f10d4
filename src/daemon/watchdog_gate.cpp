// SPDX-License-Identifier: Apache-2.0
#include "watchdog_gate.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace sdh::daemon {

WatchdogGate::WatchdogGate(double ping_interval_s, std::uint64_t heartbeat_at_start)
    : ping_interval_s_(ping_interval_s), heartbeat_at_last_ping_(heartbeat_at_start) {
  if (!std::isfinite(ping_interval_s) || ping_interval_s <= 0.0) {
    throw std::invalid_argument("watchdog ping interval must be a positive number of seconds (got " +
                                std::to_string(ping_interval_s) + ")");
  }
}

bool WatchdogGate::should_ping(std::uint64_t heartbeat_now, double now_s) {
  const bool due = !last_ping_s_ || now_s - *last_ping_s_ >= ping_interval_s_;
  if (!due) return false;
  if (heartbeat_now == heartbeat_at_last_ping_) {
    ++withheld_;
    frozen_ = true;
    return false;
  }
  heartbeat_at_last_ping_ = heartbeat_now;
  last_ping_s_ = now_s;
  ++pings_;
  frozen_ = false;
  return true;
}

}  // namespace sdh::daemon
