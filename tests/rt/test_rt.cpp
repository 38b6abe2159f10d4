// Real-time support: the SPSC queue across threads, histogram percentiles, the periodic loop's
// overrun policy, and real-time set-up in each mode.
#include "sdh/rt/latency_histogram.hpp"
#include "sdh/rt/periodic_loop.hpp"
#include "sdh/rt/realtime_setup.hpp"
#include "sdh/rt/spsc_queue.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <cstdint>
#include <thread>

#include <pthread.h>
#include <sys/mman.h>

using namespace sdh::rt;

TEST_CASE("spsc: every element arrives once, in order, across two threads", "[rt]") {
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
  for (int i = 0; i < 90; ++i) h.record(10'500);   // 10 µs bin
  for (int i = 0; i < 9; ++i) h.record(50'200);    // 50 µs bin
  h.record(20'000'000);                            // 20 ms: overflow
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
  PeriodicLoop loop(1'000'000);  // 1 ms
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
