// SPDX-License-Identifier: Apache-2.0
// WatchdogGate: WATCHDOG=1 only while the control loop's heartbeat advances, and never more
// often than the ping interval.
#include "watchdog_gate.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

using namespace sdh::daemon;
using Catch::Detail::Approx;

namespace {

/// Runs the gate for `duration_s` with checks every `check_s`, the heartbeat moving by `step`
/// per check; returns the times it said ping.
std::vector<double> run(WatchdogGate& gate, std::uint64_t& heartbeat, double start_s, double duration_s, double check_s,
                        std::uint64_t step) {
  std::vector<double> pings;
  const int checks = static_cast<int>(std::lround(duration_s / check_s));
  for (int i = 1; i <= checks; ++i) {
    const double now_s = start_s + i * check_s;
    heartbeat += step;
    if (gate.should_ping(heartbeat, now_s)) pings.push_back(now_s);
  }
  return pings;
}

}  // namespace

TEST_CASE("an advancing heartbeat is pinged about once per ping interval", "[watchdog_gate]") {
  WatchdogGate gate(1.0);
  CHECK(gate.check_interval_s() == Approx(0.5));
  std::uint64_t heartbeat = 0;
  const std::vector<double> pings = run(gate, heartbeat, 0.0, 10.0, gate.check_interval_s(), 100);
  REQUIRE(pings.size() == 10);  // at 0.5, 1.5, ... 9.5
  CHECK(pings.front() == Approx(0.5));
  for (std::size_t i = 1; i < pings.size(); ++i) CHECK(pings[i] - pings[i - 1] == Approx(1.0));
  CHECK(gate.pings() == 10);
  CHECK(gate.withheld() == 0);
  CHECK_FALSE(gate.heartbeat_frozen());
}

TEST_CASE("a heartbeat that never moves is never pinged, and every due check is withheld", "[watchdog_gate]") {
  WatchdogGate gate(1.0, 42);
  std::uint64_t heartbeat = 42;
  CHECK(run(gate, heartbeat, 0.0, 10.0, 0.5, 0).empty());
  CHECK(gate.pings() == 0);
  CHECK(gate.withheld() == 20);  // no ping yet, so every check is due
  CHECK(gate.heartbeat_frozen());
}

TEST_CASE("the first ping waits for the heartbeat to move from its value at start", "[watchdog_gate]") {
  WatchdogGate gate(1.0, 7);
  CHECK_FALSE(gate.should_ping(7, 0.0));
  CHECK(gate.heartbeat_frozen());
  CHECK(gate.should_ping(8, 0.1));  // no earlier ping to keep a distance from
  CHECK_FALSE(gate.heartbeat_frozen());
}

TEST_CASE("after a stall at most one more ping, then none until the heartbeat moves again", "[watchdog_gate]") {
  WatchdogGate gate(1.0);
  std::uint64_t heartbeat = 0;
  REQUIRE(run(gate, heartbeat, 0.0, 5.0, 0.25, 10).size() == 5);
  const std::uint64_t pings_before = gate.pings();

  // The loop ticked a few times since the last ping and then froze.
  heartbeat += 3;
  const std::vector<double> after_stall = run(gate, heartbeat, 5.0, 20.0, 0.25, 0);
  CHECK(after_stall.size() <= 1);
  CHECK(gate.pings() - pings_before == after_stall.size());
  CHECK(gate.heartbeat_frozen());
  CHECK(gate.withheld() >= 18);  // 20 s of due checks without a ping

  // It runs again: the next due check pings.
  const std::vector<double> resumed = run(gate, heartbeat, 25.0, 2.0, 0.25, 10);
  REQUIRE_FALSE(resumed.empty());
  CHECK(resumed.front() == Approx(25.25));
  CHECK_FALSE(gate.heartbeat_frozen());
}

TEST_CASE("two pings are never closer than the ping interval, however often it is asked", "[watchdog_gate]") {
  WatchdogGate gate(0.1);
  std::uint64_t heartbeat = 0;
  const std::vector<double> pings = run(gate, heartbeat, 0.0, 3.0, 0.001, 1);
  REQUIRE(pings.size() >= 29);
  for (std::size_t i = 1; i < pings.size(); ++i) {
    INFO("pings at " << pings[i - 1] << " and " << pings[i]);
    CHECK(pings[i] - pings[i - 1] >= 0.1 - 1e-9);
  }
  CHECK(gate.withheld() == 0);  // the heartbeat moved on every check
}

TEST_CASE("a ping interval that is not a positive number is refused", "[watchdog_gate]") {
  for (const double bad :
       {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    INFO(bad);
    CHECK_THROWS_AS(WatchdogGate(bad), std::invalid_argument);
  }
  CHECK_THROWS_WITH(WatchdogGate(-2.0), Catch::Contains("positive number of seconds"));
}
