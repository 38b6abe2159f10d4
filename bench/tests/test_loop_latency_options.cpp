// SPDX-License-Identifier: Apache-2.0
// The sdh-loop-latency command line and the cyclictest command line that mirrors it.
#include "loop_latency_options.hpp"

#include <catch2/catch.hpp>

using namespace sdh::bench;
using sdh::rt::RealtimeMode;
using Args = std::vector<std::string>;

TEST_CASE("loop latency options default to the daemon's rate and priority, 30 s, warn") {
  const ParsedLoopLatencyOptions parsed = parse_loop_latency_options({});
  REQUIRE(parsed.options);
  const LoopLatencyOptions& o = *parsed.options;
  CHECK(o.rate_hz == 100.0);
  CHECK(period_us(o) == 10'000);
  CHECK(o.priority == 80);
  CHECK(o.cpu == -1);
  CHECK(o.seconds == 30);
  CHECK(o.realtime == RealtimeMode::warn);
}

TEST_CASE("loop latency options take every flag") {
  const ParsedLoopLatencyOptions parsed = parse_loop_latency_options(
      {"--rate", "1000", "--priority", "90", "--cpu", "1", "--seconds", "5", "--realtime", "enforce"});
  REQUIRE(parsed.options);
  const LoopLatencyOptions& o = *parsed.options;
  CHECK(period_us(o) == 1'000);
  CHECK(o.priority == 90);
  CHECK(o.cpu == 1);
  CHECK(o.seconds == 5);
  CHECK(o.realtime == RealtimeMode::enforce);
  CHECK(parse_loop_latency_options({"--realtime", "ignore"}).options->realtime == RealtimeMode::ignore);
  // A period that is not a whole number of µs is rounded, for both sides alike.
  CHECK(period_us(*parse_loop_latency_options({"--rate", "300"}).options) == 3'333);
}

TEST_CASE("loop latency options refuse what cannot be measured, naming the option") {
  const auto error_of = [](const Args& args) {
    const ParsedLoopLatencyOptions parsed = parse_loop_latency_options(args);
    CHECK_FALSE(parsed.options);
    return parsed.error;
  };
  CHECK(error_of({"--rate"}) == "--rate needs a value");
  CHECK(error_of({"--rate", "0"}) == "bad value for --rate: '0' (expected 1-10000 Hz)");
  CHECK(error_of({"--rate", "fast"}) == "bad value for --rate: 'fast' (expected 1-10000 Hz)");
  CHECK(error_of({"--priority", "100"}) == "bad value for --priority: '100' (expected 1-99)");
  CHECK(error_of({"--cpu", "-1"}) == "bad value for --cpu: '-1' (expected a CPU number)");
  CHECK(error_of({"--seconds", "2.5"}) == "bad value for --seconds: '2.5' (expected 1-86400 whole seconds)");
  CHECK(error_of({"--realtime", "always"}) == "bad value for --realtime: 'always' (expected enforce, warn or ignore)");
  CHECK(error_of({"--bogus", "1"}) == "unknown option --bogus");
  // --help is no error: no options and no message.
  const ParsedLoopLatencyOptions help = parse_loop_latency_options({"--help"});
  CHECK_FALSE(help.options);
  CHECK(help.error.empty());
}

TEST_CASE("cyclictest runs one thread with the loop's period, priority, duration and CPU") {
  LoopLatencyOptions o;
  CHECK(cyclictest_command(o, 10'000) ==
        Args{"cyclictest", "-q", "-t", "1", "-i", "10000", "-D", "30", "-h", "10000", "-p", "80", "-m"});
  o.rate_hz = 1000.0;
  o.priority = 70;
  o.cpu = 1;
  o.seconds = 12;
  CHECK(cyclictest_command(o, 500) ==
        Args{"cyclictest", "-q", "-t", "1", "-i", "1000", "-D", "12", "-h", "500", "-p", "70", "-m", "-a", "1"});
  // ignore: the loop stays SCHED_OTHER and unlocked, so does cyclictest.
  o.realtime = RealtimeMode::ignore;
  CHECK(cyclictest_command(o, 500) ==
        Args{"cyclictest", "-q", "-t", "1", "-i", "1000", "-D", "12", "-h", "500", "--policy=other", "-a", "1"});
}
