// SPDX-License-Identifier: Apache-2.0
#pragma once
// The real-time thread: set up for real-time work (rt/realtime_setup.hpp), then a PeriodicLoop
// that wakes every kLinkServicePeriod_s (or at the configured rate, when that is faster). At each
// control tick, at the configured rate on deadlines of its own, its body services both links,
// runs one ControlTick and services the links again so that what the tick sent leaves at once;
// on the wake-ups between ticks it serves only the joint link (ControlTick::serve_links), so that
// each request follows the reply before it within a millisecond. The loop reports give the
// ticks' wake-up latency, loop time and overruns. Each tick advances a heartbeat that the
// watchdog reads from another thread. Nothing in the loop allocates, locks or blocks.

#include "control_tick.hpp"
#include "hand_transport.hpp"

#include "sdh/rt/periodic_loop.hpp"
#include "sdh/rt/realtime_setup.hpp"

#include <atomic>
#include <cstdint>
#include <thread>

namespace sdh::daemon {

class ControlThread {
 public:
  /// Everything must outlive the thread.
  ControlThread(const DaemonConfig& config, ControlTick& tick, HandTransport& joints, HandTransport& tactile);
  ~ControlThread();
  ControlThread(const ControlThread&) = delete;
  ControlThread& operator=(const ControlThread&) = delete;

  /// Starts the thread and waits until it has applied the real-time settings; returns their
  /// report. With ok false (enforce mode) the loop did not start.
  rt::RealtimeReport start();
  /// Asks the loop to end after its current tick and waits for it.
  void stop();

  /// Ticks run so far; advances only while the loop runs.
  std::uint64_t heartbeat() const { return heartbeat_.load(std::memory_order_relaxed); }

 private:
  void run();

  DaemonConfig config_;
  ControlTick& tick_;
  HandTransport& joints_;
  HandTransport& tactile_;
  std::int64_t tick_period_ns_;
  rt::PeriodicLoop loop_;   ///< the thread's wake-ups
  rt::PeriodicLoop ticks_;  ///< the control ticks' deadlines and statistics, kept on loop_'s wake-ups
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> heartbeat_{0};
  std::atomic<bool> setup_done_{false};
  rt::RealtimeReport report_{};
};

}  // namespace sdh::daemon
