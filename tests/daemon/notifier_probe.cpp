// SPDX-License-Identifier: Apache-2.0
// The daemon's watchdog wiring on its own, for the test that plays systemd around it
// (test_watchdog_under_systemd.cpp): a stand-in control thread advances a heartbeat at 100 Hz;
// the main thread, as the daemon's housekeeping thread would, sends READY=1, asks WatchdogGate
// at its check interval and sends WATCHDOG=1 when told, and says in STATUS= when it withholds the
// watchdog. Commands on stdin, one per line: "stall" ends the control thread (the heartbeat
// freezes), "advance" starts it again, "stop" or the end of input shuts down with STOPPING=1.
#include "service_notifier.hpp"
#include "watchdog_gate.hpp"

#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <string>
#include <thread>

using namespace sdh::daemon;

namespace {

double monotonic_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// Stands in for the real-time loop: one heartbeat per 10 ms tick while it runs.
class FakeControlThread {
 public:
  explicit FakeControlThread(std::atomic<std::uint64_t>& heartbeat) : heartbeat_(heartbeat) {}
  ~FakeControlThread() { stop(); }
  void start() {
    if (thread_.joinable()) return;
    running_ = true;
    thread_ = std::thread([this] {
      while (running_) {
        heartbeat_.fetch_add(1, std::memory_order_relaxed);
        std::this_thread::sleep_for(std::chrono::milliseconds(10));  // the tick period
      }
    });
  }
  void stop() {
    running_ = false;
    if (thread_.joinable()) thread_.join();
  }

 private:
  std::atomic<std::uint64_t>& heartbeat_;
  std::atomic<bool> running_{false};
  std::thread thread_;
};

/// Complete lines read from stdin since the last call; `ended` once the input has closed.
struct Input {
  std::string pending;
  bool ended = false;

  bool next_line(std::string& line) {
    const std::size_t newline = pending.find('\n');
    if (newline == std::string::npos) return false;
    line = pending.substr(0, newline);
    pending.erase(0, newline + 1);
    return true;
  }
  void read_available() {
    char buffer[256];
    const ssize_t n = ::read(STDIN_FILENO, buffer, sizeof buffer);
    if (n <= 0) {
      ended = true;
    } else {
      pending.append(buffer, static_cast<std::size_t>(n));
    }
  }
};

void report(const NotifyResult& r) {
  if (r.outcome != NotifyOutcome::sent) std::cerr << "notifier_probe: " << r.error << std::endl;
}

}  // namespace

int main() {
  ServiceNotifier notifier;
  std::cout << notifier.describe() << std::endl;
  if (!notifier.watchdog().enabled) {
    std::cerr << "notifier_probe: needs a watchdog: " << notifier.watchdog().reason << std::endl;
    return 2;
  }
  std::atomic<std::uint64_t> heartbeat{0};
  FakeControlThread control(heartbeat);
  WatchdogGate gate(notifier.watchdog().ping_interval_s, heartbeat.load());
  control.start();
  report(notifier.ready("heartbeat advancing"));

  const int check_ms = static_cast<int>(std::ceil(gate.check_interval_s() * 1000.0));
  Input input;
  bool withheld_reported = false;
  for (;;) {
    pollfd stdin_ready{STDIN_FILENO, POLLIN, 0};
    if (::poll(&stdin_ready, 1, check_ms) > 0) input.read_available();
    for (std::string line; input.next_line(line);) {
      if (line == "stall") control.stop();
      if (line == "advance") {
        control.start();
        report(notifier.status("heartbeat advancing"));
      }
      if (line == "stop") input.ended = true;
    }
    if (input.ended) break;

    const std::uint64_t now = heartbeat.load(std::memory_order_relaxed);
    if (gate.should_ping(now, monotonic_s())) {
      report(notifier.watchdog_ping());
      withheld_reported = false;
    } else if (gate.heartbeat_frozen() && !withheld_reported) {
      report(notifier.status("control loop heartbeat frozen at " + std::to_string(now) + "; watchdog withheld"));
      withheld_reported = true;
    }
  }
  control.stop();
  report(notifier.stopping("stopping"));
  std::cout << "pings " << gate.pings() << ", withheld " << gate.withheld() << std::endl;
  return 0;
}
