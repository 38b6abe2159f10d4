// SPDX-License-Identifier: Apache-2.0
#include "control_thread.hpp"

#include <cmath>

namespace sdh::daemon {

ControlThread::ControlThread(const DaemonConfig& config, ControlTick& tick, HandTransport& joints,
                             HandTransport& tactile)
    : config_(config),
      tick_(tick),
      joints_(joints),
      tactile_(tactile),
      loop_(static_cast<std::int64_t>(std::llround(1e9 / config.loop_rate_hz))) {}

ControlThread::~ControlThread() { stop(); }

rt::RealtimeReport ControlThread::start() {
  thread_ = std::thread([this] { run(); });
  // Start-up only: the set-up takes a few milliseconds (the heap reserve is touched page by page).
  while (!setup_done_.load(std::memory_order_acquire)) std::this_thread::yield();
  if (!report_.ok) thread_.join();
  return report_;
}

void ControlThread::stop() {
  stop_.store(true, std::memory_order_relaxed);
  if (thread_.joinable()) thread_.join();
}

void ControlThread::run() {
  report_ = rt::apply_realtime_settings(config_.realtime);
  const bool ok = report_.ok;
  setup_done_.store(true, std::memory_order_release);
  if (!ok) return;

  tick_.report_loop(&loop_.stats());
  const std::int64_t start_ns = rt::monotonic_ns();
  loop_.run(
      [this, start_ns](std::int64_t now_ns) {
        joints_.channel().service();
        tactile_.channel().service();
        const double now_s = static_cast<double>(now_ns - start_ns) * 1e-9;
        tick_.run(now_s, LinkIo{joints_.channel(), joints_.bus_off(), joints_.last_errno()},
                  LinkIo{tactile_.channel(), tactile_.bus_off(), tactile_.last_errno()});
        joints_.channel().service();
        tactile_.channel().service();
        heartbeat_.fetch_add(1, std::memory_order_relaxed);
      },
      stop_);
}

}  // namespace sdh::daemon
