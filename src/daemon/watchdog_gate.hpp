// SPDX-License-Identifier: Apache-2.0
#pragma once
// The rule behind the daemon's WATCHDOG=1: systemd is told the daemon is alive only while its
// real-time loop is, so a control thread that hangs (a deadlock, a blocking call, a priority
// inversion) gets the daemon killed and restarted even though its other threads still run.
//
// The control thread increments a heartbeat once per tick:
//   std::atomic<std::uint64_t> heartbeat;               // shared, outlives both threads
//   heartbeat.fetch_add(1, std::memory_order_relaxed);  // RT thread, each tick; wait-free
// A non-real-time thread asks the gate at least every check_interval_s() and pings when told:
//   if (gate.should_ping(heartbeat.load(std::memory_order_relaxed), monotonic_s()))
//     notifier.watchdog_ping();
// Only the count matters, never the data around it, so relaxed ordering is enough. Pure logic:
// no clock, no I/O; times are seconds on a monotonic clock (CLOCK_MONOTONIC).

#include <cstdint>
#include <optional>

namespace sdh::daemon {

class WatchdogGate {
 public:
  /// `ping_interval_s`: the shortest time between two pings, half of systemd's WatchdogSec=
  /// (ServiceNotifier::watchdog().ping_interval_s). `heartbeat_at_start`: the heartbeat's value
  /// when the gate is made; the first ping waits until it has moved from there.
  /// Throws std::invalid_argument unless `ping_interval_s` is finite and positive.
  explicit WatchdogGate(double ping_interval_s, std::uint64_t heartbeat_at_start = 0);

  /// True when WATCHDOG=1 should be sent now: a ping is due (none yet, or the last one at least
  /// ping_interval_s ago) and the heartbeat has moved since the last ping. A due ping that the
  /// frozen heartbeat holds back is counted in withheld().
  bool should_ping(std::uint64_t heartbeat_now, double now_s);

  double ping_interval_s() const { return ping_interval_s_; }
  /// How often to call should_ping: twice per ping interval, so that a ping is never later than
  /// 1.5 ping intervals (0.75 WatchdogSec) after the previous one while the loop runs.
  double check_interval_s() const { return ping_interval_s_ / 2.0; }
  std::uint64_t pings() const { return pings_; }
  std::uint64_t withheld() const { return withheld_; }
  /// The last due check found the heartbeat frozen. It becomes true when a stall is first seen
  /// (the moment to log that the watchdog is being withheld) and stays so until the next ping.
  bool heartbeat_frozen() const { return frozen_; }

 private:
  double ping_interval_s_;
  std::uint64_t heartbeat_at_last_ping_;
  std::optional<double> last_ping_s_;
  std::uint64_t pings_ = 0;
  std::uint64_t withheld_ = 0;
  bool frozen_ = false;
};

}  // namespace sdh::daemon
