// SPDX-License-Identifier: Apache-2.0
// cyclictest run beside the loop, for real: without privileges (real-time mode ignore, so it
// stays SCHED_OTHER like the loop), ended by its duration or early, and not installed at all.
#include "cyclictest_side.hpp"

#include <catch2/catch.hpp>

#include <cstdlib>
#include <string>

using namespace sdh::bench;

namespace {

LoopLatencyOptions unprivileged(int seconds) {
  LoopLatencyOptions o;
  o.rate_hz = 1000.0;
  o.seconds = seconds;
  o.realtime = sdh::rt::RealtimeMode::ignore;
  return o;
}

constexpr int kGenerous_ms = 30'000;

}  // namespace

TEST_CASE("cyclictest beside the loop: its measuring thread seen in /proc, its histogram read back") {
  CyclictestSide side(unprivileged(1));
  REQUIRE(side.problem().empty());
  side.wait_until_measuring(kGenerous_ms);
  REQUIRE(side.settings());
  CHECK_FALSE(side.settings()->fifo);
  CHECK_FALSE(side.settings()->memory_locked);
  CHECK_FALSE(side.settings()->cpus.empty());
  side.finish(false, kGenerous_ms);
  INFO(side.problem());
  REQUIRE(side.histogram());
  const CyclictestHistogram& h = *side.histogram();
  CHECK(h.bins == sdh::rt::LatencyHistogram::kBins);
  CHECK(h.latency.count() == h.in_bins + h.overflows);
  CHECK(h.latency.count() >= 1);
  CHECK(h.latency.max_ns() == h.max_us * 1000);
}

TEST_CASE("cyclictest beside the loop: an interrupted run still gives its histogram") {
  CyclictestSide side(unprivileged(600));
  side.wait_until_measuring(kGenerous_ms);
  side.finish(true, kGenerous_ms);
  INFO(side.problem());
  REQUIRE(side.histogram());
  CHECK(side.problem().empty());
}

TEST_CASE("cyclictest not installed: the problem says so and where it comes from") {
  const std::string path = std::getenv("PATH");
  ::setenv("PATH", "/nonexistent", 1);
  CyclictestSide side(unprivileged(1));
  ::setenv("PATH", path.c_str(), 1);
  CHECK(side.problem() ==
        "cannot start cyclictest: posix_spawnp: No such file or directory (cyclictest is in Debian's rt-tests; "
        "scripts/install-deps installs it)");
  side.wait_until_measuring(kGenerous_ms);
  side.finish(false, kGenerous_ms);
  CHECK_FALSE(side.histogram());
  CHECK_FALSE(side.settings());
}
