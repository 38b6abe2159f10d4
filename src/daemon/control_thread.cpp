// SPDX-License-Identifier: Apache-2.0
#include "control_thread.hpp"

#include <algorithm>
#include <cmath>

namespace sdh::daemon {

namespace {

std::int64_t period_ns(double rate_hz) { return static_cast<std::int64_t>(std::llround(1e9 / rate_hz)); }

}  // namespace

ControlThread::ControlThread(const DaemonConfig& config, ControlTick& tick, HandTransport& joints,
                             HandTransport& tactile)
    : config_(config),
      tick_(tick),
      joints_(joints),
      tactile_(tactile),
      tick_period_ns_(period_ns(config.loop_rate_hz)),
      loop_(std::min(tick_period_ns_, period_ns(1.0 / kLinkServicePeriod_s))),
      ticks_(tick_period_ns_) {}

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

  // The reports give the control ticks' figures: the loop wakes more often, to serve the links.
  tick_.report_loop(&ticks_.stats());
  const std::int64_t start_ns = rt::monotonic_ns();
  std::int64_t tick_deadline_ns = start_ns + loop_.period_ns();
  loop_.run(
      [this, start_ns, &tick_deadline_ns](std::int64_t now_ns) {
        const double now_s = static_cast<double>(now_ns - start_ns) * 1e-9;
        const LinkIo joints{joints_.channel(), joints_.bus_off(), joints_.last_errno()};
        const LinkIo tactile{tactile_.channel(), tactile_.bus_off(), tactile_.last_errno()};
        joints_.channel().service();
        if (now_ns < tick_deadline_ns) {
          tick_.serve_links(now_s, joints, tactile);
          joints_.channel().service();
          return;
        }
        tactile_.channel().service();
        tick_.run(now_s, joints, tactile);
        joints_.channel().service();
        tactile_.channel().service();
        const std::int64_t done_ns = rt::monotonic_ns();
        ticks_.record(tick_deadline_ns, now_ns, done_ns);
        tick_deadline_ns = ticks_.next_deadline(tick_deadline_ns, done_ns);
        heartbeat_.fetch_add(1, std::memory_order_relaxed);
      },
      stop_);
}

}  // namespace sdh::daemon
