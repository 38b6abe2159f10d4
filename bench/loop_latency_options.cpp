// SPDX-License-Identifier: Apache-2.0
#include "loop_latency_options.hpp"

#include <sched.h>

#include <charconv>
#include <cmath>
#include <string_view>

namespace sdh::bench {

const char* const kLoopLatencyUsage =
    "usage: sdh-loop-latency [--rate HZ] [--priority N] [--cpu N] [--seconds S]\n"
    "                        [--realtime enforce|warn|ignore]\n"
    "  Runs the control loop (a PeriodicLoop stepping the manipulation core on two tactile pads)\n"
    "  and cyclictest side by side for S seconds with the same period, SCHED_FIFO priority and CPU,\n"
    "  then prints both latency histograms' count, p50, p99, p99.9 and max in µs.\n"
    "  --rate HZ      loop rate, 1-10000 (default 100, the daemon's); the period is rounded to 1 µs\n"
    "  --priority N   SCHED_FIFO priority, 1-99 (default 80)\n"
    "  --cpu N        pin the loop and cyclictest's thread to CPU N (default: the loop is not pinned;\n"
    "                 cyclictest pins its thread to a CPU of its choice all the same)\n"
    "  --seconds S    whole seconds to measure, 1-86400 (default 30)\n"
    "  --realtime M   enforce: refuse to run without SCHED_FIFO and locked memory; warn (default):\n"
    "                 say what is missing and run anyway; ignore: neither side tries (SCHED_OTHER)\n";

namespace {

bool parse_double(std::string_view text, double& out) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc{} && end == text.data() + text.size() && std::isfinite(out);
}

bool parse_int(std::string_view text, int& out) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc{} && end == text.data() + text.size();
}

ParsedLoopLatencyOptions failure(std::string message) { return {std::nullopt, std::move(message)}; }

}  // namespace

std::int64_t period_us(const LoopLatencyOptions& options) { return std::llround(1e6 / options.rate_hz); }

ParsedLoopLatencyOptions parse_loop_latency_options(const std::vector<std::string>& args) {
  LoopLatencyOptions o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& flag = args[i];
    if (flag == "--help" || flag == "-h") return {std::nullopt, ""};
    if (i + 1 >= args.size()) return failure(flag + " needs a value");
    const std::string& value = args[++i];
    const auto bad = [&](const char* expected) {
      return failure("bad value for " + flag + ": '" + value + "' (expected " + expected + ")");
    };
    if (flag == "--rate") {
      if (!parse_double(value, o.rate_hz) || o.rate_hz < 1.0 || o.rate_hz > 10'000.0) {
        return bad("1-10000 Hz");
      }
    } else if (flag == "--priority") {
      if (!parse_int(value, o.priority) || o.priority < 1 || o.priority > 99) return bad("1-99");
    } else if (flag == "--cpu") {
      if (!parse_int(value, o.cpu) || o.cpu < 0 || o.cpu >= CPU_SETSIZE) return bad("a CPU number");
    } else if (flag == "--seconds") {
      if (!parse_int(value, o.seconds) || o.seconds < 1 || o.seconds > 86'400) {
        return bad("1-86400 whole seconds");
      }
    } else if (flag == "--realtime") {
      if (value == "enforce") {
        o.realtime = rt::RealtimeMode::enforce;
      } else if (value == "warn") {
        o.realtime = rt::RealtimeMode::warn;
      } else if (value == "ignore") {
        o.realtime = rt::RealtimeMode::ignore;
      } else {
        return bad("enforce, warn or ignore");
      }
    } else {
      return failure("unknown option " + flag);
    }
  }
  return {o, ""};
}

std::vector<std::string> cyclictest_command(const LoopLatencyOptions& options, int histogram_bins) {
  std::vector<std::string> argv = {"cyclictest", "-q",
                                   "-t",         "1",
                                   "-i",         std::to_string(period_us(options)),
                                   "-D",         std::to_string(options.seconds),
                                   "-h",         std::to_string(histogram_bins)};
  if (options.realtime == rt::RealtimeMode::ignore) {
    argv.push_back("--policy=other");
  } else {
    argv.insert(argv.end(), {"-p", std::to_string(options.priority), "-m"});
  }
  if (options.cpu >= 0) argv.insert(argv.end(), {"-a", std::to_string(options.cpu)});
  return argv;
}

}  // namespace sdh::bench
