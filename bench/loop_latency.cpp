// SPDX-License-Identifier: Apache-2.0
// sdh-loop-latency: the control loop's wake-up latency and loop time beside cyclictest's latency,
// measured at the same time with the same period, SCHED_FIFO priority, memory locking and CPU.
// cyclictest is the reference for what this machine and kernel allow; the loop's wake-up
// latency should come out close to it, and its loop time says what the tick itself costs.
// Run with scripts/latency; figures are reported, never asserted.

#include "cyclictest_side.hpp"
#include "grasp_turn_tick.hpp"
#include "latency_table.hpp"
#include "loop_latency_options.hpp"

#include "sdh/rt/periodic_loop.hpp"
#include "sdh/rt/realtime_setup.hpp"

#include <signal.h>

#include <atomic>
#include <cstdio>
#include <memory>

namespace {

using namespace sdh;
using namespace sdh::bench;

/// How long cyclictest may take to start its measuring thread, and to end after its duration.
constexpr int kStartTimeout_ms = 5'000;
constexpr int kEndTimeout_ms = 10'000;

// Set by the loop's body at the end of the run, or by SIGINT / SIGTERM (lock-free, so a signal
// handler may store to it).
std::atomic<bool> g_stop{false};
std::atomic<bool> g_interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void request_stop(int) {
  g_interrupted.store(true);
  g_stop.store(true);
}

void install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = request_stop;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

const char* to_string(rt::RealtimeMode mode) {
  switch (mode) {
    case rt::RealtimeMode::enforce: return "enforce";
    case rt::RealtimeMode::warn: return "warn";
    case rt::RealtimeMode::ignore: return "ignore";
  }
  return "?";
}

int run(const LoopLatencyOptions& options) {
  const std::int64_t period_ns = period_us(options) * 1000;
  std::printf("sdh-loop-latency: %g Hz (period %lld µs), SCHED_FIFO priority %d, CPU %s, %d s, real-time %s\n",
              options.rate_hz, static_cast<long long>(period_us(options)), options.priority,
              options.cpu >= 0 ? std::to_string(options.cpu).c_str() : "not pinned", options.seconds,
              to_string(options.realtime));
  std::fflush(stdout);

  // Everything the loop touches exists before memory is locked; cyclictest starts before this
  // thread takes its real-time scheduling and affinity, which a child would inherit.
  auto tick = std::make_unique<GraspTurnTick>();
  auto loop = std::make_unique<rt::PeriodicLoop>(period_ns);
  CyclictestSide cyclictest(options);

  rt::RealtimeSettings settings;
  settings.mode = options.realtime;
  settings.priority = options.priority;
  settings.cpu = options.cpu;
  const rt::RealtimeReport report = rt::apply_realtime_settings(settings);
  if (!report.problems.empty()) {
    std::fprintf(stderr, "sdh-loop-latency: real-time set-up:\n%s", report.problems.c_str());
  }
  if (!report.ok) {
    std::fprintf(stderr, "sdh-loop-latency: --realtime enforce: not measuring\n");
    return 1;
  }
  install_stop_handlers();
  cyclictest.wait_until_measuring(kStartTimeout_ms);
  const std::optional<ThreadSettings> ours = calling_thread_settings();

  const std::int64_t start_ns = rt::monotonic_ns();
  const std::int64_t end_ns = start_ns + std::int64_t{options.seconds} * 1'000'000'000;
  loop->run(
      [&](std::int64_t now_ns) {
        tick->tick(static_cast<double>(now_ns - start_ns) * 1e-9);
        if (now_ns >= end_ns) g_stop.store(true, std::memory_order_relaxed);
      },
      g_stop);
  cyclictest.finish(g_interrupted.load(), kEndTimeout_ms);

  const rt::LoopStats& stats = loop->stats();
  std::vector<LatencyColumn> columns = {
      {"loop wake-up", &stats.wakeup_latency, stats.overruns, stats.skipped_periods, ours},
      {"loop time", &stats.loop_time, std::nullopt, std::nullopt, ours},
      {"cyclictest", cyclictest.histogram() ? &cyclictest.histogram()->latency : nullptr, std::nullopt, std::nullopt,
       cyclictest.settings()},
  };
  std::printf("\n%s\n", format_latency_table(columns).c_str());
  if (!cyclictest.problem().empty()) {
    std::printf("cyclictest not measured: %s\n", cyclictest.problem().c_str());
  }
  const TickCounts& done = tick->counts();
  const auto n = [](std::uint64_t count) { return static_cast<unsigned long long>(count); };
  std::printf(
      "control tick: %llu ticks (%llu with a tactile frame), %llu grasps, %llu turns started, "
      "%llu refused, %llu releases\n",
      n(done.ticks), n(done.tactile_frames), n(done.grasps), n(done.turns_started), n(done.turns_refused),
      n(done.opened));
  if (g_interrupted.load()) {
    std::printf("interrupted before %d s: the figures cover the time measured\n", options.seconds);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const ParsedLoopLatencyOptions parsed = parse_loop_latency_options(std::vector<std::string>(argv + 1, argv + argc));
  if (!parsed.options) {
    if (!parsed.error.empty()) std::fprintf(stderr, "sdh-loop-latency: %s\n", parsed.error.c_str());
    std::fprintf(parsed.error.empty() ? stdout : stderr, "%s", kLoopLatencyUsage);
    return parsed.error.empty() ? 0 : 2;
  }
  return run(*parsed.options);
}
