// SPDX-License-Identifier: Apache-2.0
// Real-time support: the SPSC queue across threads, histogram percentiles, the periodic loop's
// overrun policy, and real-time set-up in each mode and under a locked-memory limit.
#include "sdh/rt/latency_histogram.hpp"
#include "sdh/rt/periodic_loop.hpp"
#include "sdh/rt/realtime_setup.hpp"
#include "sdh/rt/spsc_queue.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>

#include <linux/capability.h>
#include <pthread.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

using namespace sdh::rt;

TEST_CASE("spsc: every element arrives once, in order, across two threads", "[rt][threads]") {
  SpscQueue<std::uint64_t, 64> queue;
  constexpr std::uint64_t kCount = 500'000;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kCount;) {
      if (queue.try_push(i)) ++i;
    }
  });
  std::uint64_t expected = 0;
  while (expected < kCount) {
    if (const auto v = queue.try_pop()) {
      REQUIRE(*v == expected);
      ++expected;
    }
  }
  producer.join();
  CHECK(queue.empty());
}

TEST_CASE("spsc: a full queue refuses, an empty one gives nothing", "[rt]") {
  SpscQueue<int, 3> queue;
  CHECK_FALSE(queue.try_pop());
  CHECK(queue.try_push(1));
  CHECK(queue.try_push(2));
  CHECK(queue.try_push(3));
  CHECK_FALSE(queue.try_push(4));
  CHECK(*queue.try_pop() == 1);
  CHECK(queue.try_push(4));
  CHECK(*queue.try_pop() == 2);
  CHECK(*queue.try_pop() == 3);
  CHECK(*queue.try_pop() == 4);
  CHECK_FALSE(queue.try_pop());
}

TEST_CASE("histogram: percentiles by bin, the exact maximum, and overflow", "[rt]") {
  LatencyHistogram h;
  for (int i = 0; i < 90; ++i) h.record(10'500);  // 10 µs bin
  for (int i = 0; i < 9; ++i) h.record(50'200);   // 50 µs bin
  h.record(20'000'000);                           // 20 ms: overflow
  CHECK(h.count() == 100);
  CHECK(h.overflow() == 1);
  CHECK(h.percentile_us(0.5) == 11.0);
  CHECK(h.percentile_us(0.9) == 11.0);
  CHECK(h.percentile_us(0.95) == 51.0);
  CHECK(h.percentile_us(0.999) == 20'000.0);
  CHECK(h.percentile_us(1.0) == 20'000.0);
  CHECK(h.max_ns() == 20'000'000);
  h.record(-5);  // a clock that stepped back counts as on time
  CHECK(h.count() == 101);
}

TEST_CASE("loop: an overrun skips to the next deadline in the future, never bursts", "[rt]") {
  PeriodicLoop loop(1'000'000);                                     // 1 ms
  CHECK(loop.next_deadline(10'000'000, 10'500'000) == 11'000'000);  // on time
  CHECK(loop.stats().overruns == 0);
  CHECK(loop.next_deadline(10'000'000, 11'000'000) == 12'000'000);  // exactly at the next deadline
  CHECK(loop.stats().overruns == 1);
  CHECK(loop.stats().skipped_periods == 1);
  CHECK(loop.next_deadline(10'000'000, 13'700'000) == 14'000'000);  // 3.7 ms late
  CHECK(loop.stats().overruns == 2);
  CHECK(loop.stats().skipped_periods == 1 + 3);
}

TEST_CASE("loop: runs the body once per period and records both histograms", "[rt]") {
  PeriodicLoop loop(2'000'000);
  std::atomic<bool> stop{false};
  int calls = 0;
  std::int64_t last = 0;
  const std::int64_t start = monotonic_ns();
  loop.run(
      [&](std::int64_t now) {
        REQUIRE(now > last);
        last = now;
        if (++calls == 25) stop = true;
      },
      stop);
  CHECK(calls == 25);
  CHECK(loop.stats().cycles == 25);
  CHECK(loop.stats().wakeup_latency.count() == 25);
  CHECK(loop.stats().loop_time.count() == 25);
  // Deadlines are absolute and a wake-up is never early: the 25th comes 25 periods after the
  // start at the soonest, however late any of them was.
  CHECK(last - start >= 25 * loop.period_ns());
}

TEST_CASE("real-time set-up: ignore does nothing, warn never refuses, enforce refuses on failure", "[rt]") {
  RealtimeSettings s;
  s.heap_reserve_bytes = 1u << 20;
  s.mode = RealtimeMode::ignore;
  const RealtimeReport ignored = apply_realtime_settings(s);
  CHECK(ignored.ok);
  CHECK_FALSE(ignored.fifo);
  CHECK(ignored.problems.empty());

  s.mode = RealtimeMode::enforce;
  s.cpu = 4096;  // no machine here has it: this part fails everywhere
  const RealtimeReport enforced = apply_realtime_settings(s);
  CHECK_FALSE(enforced.ok);
  CHECK(enforced.problems.find("CPU affinity to CPU 4096") != std::string::npos);

  s.mode = RealtimeMode::warn;
  const RealtimeReport warned = apply_realtime_settings(s);
  CHECK(warned.ok);
  CHECK_FALSE(warned.problems.empty());
  // Leave the test thread as it was found.
  sched_param normal{};
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);
  munlockall();
}

// Not under AddressSanitizer: its shadow memory maps terabytes, which no locked-memory limit fits.
#if !defined(__SANITIZE_ADDRESS__)
namespace {
constexpr const char* kMemlockChild = "real-time set-up under a locked-memory limit in a fresh process";
}

// Run by the test below in a fresh process of this binary (hidden: [.]), whose mappings are still
// small: cyclic tests before it leave thread stacks mapped that would not fit under the limit.
TEST_CASE(kMemlockChild, "[.][rt]") {
  // Without CAP_IPC_LOCK, mlockall must fit under RLIMIT_MEMLOCK; the limit is set just above what
  // is mapped, so mlockall succeeds and the 16 MiB reserve does not fit.
  __user_cap_header_struct header{_LINUX_CAPABILITY_VERSION_3, 0};
  __user_cap_data_struct caps[2]{};
  REQUIRE(syscall(SYS_capget, &header, caps) == 0);
  caps[0].effective &= ~(1u << CAP_IPC_LOCK);
  caps[0].permitted &= ~(1u << CAP_IPC_LOCK);
  REQUIRE(syscall(SYS_capset, &header, caps) == 0);
  std::ifstream status("/proc/self/status");
  rlim_t mapped_bytes = 0;
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmSize:", 0) == 0) mapped_bytes = rlim_t{std::stoul(line.substr(7))} << 10;
  }
  rlimit limit{};
  REQUIRE(getrlimit(RLIMIT_MEMLOCK, &limit) == 0);
  limit.rlim_cur = limit.rlim_max = std::min<rlim_t>(limit.rlim_max, mapped_bytes + (4u << 20));
  REQUIRE(setrlimit(RLIMIT_MEMLOCK, &limit) == 0);
  INFO("mapped " << (mapped_bytes >> 10) << " KiB, locked-memory limit " << (limit.rlim_cur >> 10) << " KiB");
  REQUIRE(limit.rlim_cur > mapped_bytes + (1u << 20));

  RealtimeSettings s;
  s.mode = RealtimeMode::warn;
  s.heap_reserve_bytes = 16u << 20;
  const RealtimeReport report = apply_realtime_settings(s);
  CHECK(report.ok);
  CHECK_FALSE(report.memory_locked);
  CHECK(report.problems.find("mlockall with a heap reserve of 16 MiB") != std::string::npos);
  // Unlocked again, the process can still allocate what the limit would have refused.
  void* later = std::malloc(32u << 20);
  CHECK(later != nullptr);
  std::free(later);
}

TEST_CASE("real-time set-up: a heap reserve beyond the locked-memory limit unlocks instead of failing", "[rt]") {
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    // --warn NoTests: a name that matched nothing would otherwise exit 0.
    ::execl("/proc/self/exe", "rt_tests", "--warn", "NoTests", kMemlockChild, static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  REQUIRE(waitpid(child, &status, 0) == child);
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);  // Catch's exit status: the failed assertions
}
#endif
