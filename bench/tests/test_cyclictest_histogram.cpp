// SPDX-License-Identifier: Apache-2.0
// cyclictest's -h output read into a LatencyHistogram: real captured output at 100 Hz and 1 kHz,
// overflows, and every kind of output that is not what sdh-loop-latency asked cyclictest for.
#include "cyclictest_histogram.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <string>

using namespace sdh::bench;

namespace {

std::string sample(const char* name) {
  std::ifstream in(std::string(SDH_CYCLICTEST_DATA_DIR) + "/" + name);
  REQUIRE(in);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

/// A small one-thread histogram: 3 cycles at 5 µs, 1 at 7 µs, bins 0-9, one overflow at 42 µs.
std::string small_histogram(const std::string& extra_line = "") {
  std::string text = "# Histogram\n";
  for (int us = 0; us < 10; ++us) {
    char line[32];
    std::snprintf(line, sizeof line, "%06d %06d\n", us, us == 5 ? 3 : us == 7 ? 1 : 0);
    text += line;
  }
  return text + extra_line +
         "# Total: 000000004\n# Min Latencies: 00005\n# Avg Latencies: 00012\n# Max Latencies: 00042\n"
         "# Histogram Overflows: 00001\n# Histogram Overflow at cycle number:\n# Thread 0: 00002\n";
}

}  // namespace

TEST_CASE("cyclictest at 100 Hz: every cycle, the summaries, percentiles as the loop's own") {
  const CyclictestParse parsed = parse_cyclictest_histogram(sample("cyclictest_100hz_h200.txt"));
  REQUIRE(parsed.error.empty());
  REQUIRE(parsed.histogram);
  const CyclictestHistogram& h = *parsed.histogram;
  CHECK(h.bins == 200);
  CHECK(h.in_bins == 196);
  CHECK(h.overflows == 4);
  CHECK(h.min_us == 34);
  CHECK(h.avg_us == 67);
  CHECK(h.max_us == 1675);
  // 2 s at 10 ms: the 196 binned cycles and the 4 beyond 200 µs, taken at the maximum.
  CHECK(h.latency.count() == 200);
  CHECK(h.latency.max_ns() == 1'675'000);
  CHECK(h.latency.overflow() == 0);  // 1675 µs is within the loop histogram's 10 ms
  CHECK(h.latency.percentile_us(0.5) == 45.0);
  CHECK(h.latency.percentile_us(0.9) == 82.0);
  CHECK(h.latency.percentile_us(0.99) == 1676.0);
  CHECK(h.latency.percentile_us(1.0) == 1675.0);
}

TEST_CASE("cyclictest at 1 kHz pinned to a CPU, with overflows listed by cycle") {
  const CyclictestParse parsed = parse_cyclictest_histogram(sample("cyclictest_1khz_h400_cpu1.txt"));
  REQUIRE(parsed.histogram);
  const CyclictestHistogram& h = *parsed.histogram;
  CHECK(h.bins == 400);
  CHECK(h.in_bins == 1966);
  CHECK(h.overflows == 25);
  CHECK(h.latency.count() == 1991);
  CHECK(h.min_us == 19);
  CHECK(h.latency.percentile_us(0.5) == 46.0);
  CHECK(h.latency.percentile_us(0.9) == 75.0);
  CHECK(h.latency.max_ns() == 4'828'000);
}

TEST_CASE("cyclictest with more overflows than it lists: the 'others' note is a comment") {
  const CyclictestParse parsed = parse_cyclictest_histogram(sample("cyclictest_overflow_others.txt"));
  REQUIRE(parsed.histogram);
  CHECK(parsed.histogram->bins == 30);
  CHECK(parsed.histogram->in_bins == 28);
  CHECK(parsed.histogram->overflows == 970);
  CHECK(parsed.histogram->latency.count() == 998);
  CHECK(parsed.histogram->latency.percentile_us(0.5) == 1669.0);  // most cycles overflowed
}

TEST_CASE("cyclictest output: bins, overflows at the maximum, comments skipped") {
  const CyclictestParse parsed = parse_cyclictest_histogram(small_histogram("# a note cyclictest may add\n\n"));
  REQUIRE(parsed.histogram);
  const sdh::rt::LatencyHistogram& h = parsed.histogram->latency;
  CHECK(h.count() == 5);
  CHECK(h.percentile_us(0.6) == 6.0);   // 3 of 5 in the 5 µs bin
  CHECK(h.percentile_us(0.8) == 8.0);   // the 4th at 7 µs
  CHECK(h.percentile_us(1.0) == 42.0);  // the overflow
  CHECK(parsed.histogram->bins == 10);
}

TEST_CASE("cyclictest output that is not one thread's histogram is refused, naming the line") {
  const auto error_of = [](const std::string& text) {
    const CyclictestParse parsed = parse_cyclictest_histogram(text);
    CHECK_FALSE(parsed.histogram);
    return parsed.error;
  };
  CHECK(error_of("") == "cyclictest output: empty (cyclictest printed no histogram)");
  CHECK(error_of("WARN: something\n" + small_histogram()) ==
        "cyclictest output line 1: neither a comment nor a bin line 'µs count': 'WARN: something'");
  CHECK(error_of(replaced(small_histogram(), "000003 000000", "000003 000000 000001")) ==
        "cyclictest output line 5: 2 threads' columns where one thread ran: '000003 000000 000001'");
  CHECK(error_of(replaced(small_histogram(), "# Max Latencies: 00042", "# Max Latencies: 00042 00050")) ==
        "cyclictest output line 15: 2 threads' figures where one thread ran: '# Max Latencies: 00042 00050'");
  CHECK(error_of(replaced(small_histogram(), "000004 000000", "000002 000000")) ==
        "cyclictest output line 6: a bin out of order, after bin 3: '000002 000000'");
  CHECK(error_of(replaced(small_histogram(), "000009 000000", "010000 000000")) ==
        "cyclictest output line 11: a bin beyond the 10000 µs the histogram holds: '010000 000000'");
  CHECK(error_of(replaced(small_histogram(), "000008 000000", "000008 00000x")) ==
        "cyclictest output line 10: neither a comment nor a bin line 'µs count': '000008 00000x'");
  CHECK(error_of(replaced(small_histogram(), "# Min Latencies: 00005", "# Min Latencies:")) ==
        "cyclictest output line 13: no count after the label: '# Min Latencies:'");
  CHECK(error_of(small_histogram("# Total: 000000004\n")) ==
        "cyclictest output line 13: a second '# Total:' line: '# Total: 000000004'");
  CHECK(error_of(replaced(small_histogram(), "# Avg Latencies: 00012\n", "")) ==
        "cyclictest output: no '# Avg Latencies:' line: not the histogram of cyclictest -h");
  CHECK(error_of("# Total: 0\n# Min Latencies: 0\n# Avg Latencies: 0\n# Max Latencies: 0\n# Histogram "
                 "Overflows: 0\n") == "cyclictest output: no bin lines");
  CHECK(error_of(replaced(small_histogram(), "# Total: 000000004", "# Total: 000000005")) ==
        "cyclictest output: the bins hold 4 cycles but '# Total:' says 5");
  CHECK(error_of(replaced(replaced(small_histogram(), "# Max Latencies: 00042", "# Max Latencies: 00006"),
                          "# Histogram Overflows: 00001", "# Histogram Overflows: 00000")) ==
        "cyclictest output: bin 7 has cycles but '# Max Latencies:' says 6");
  CHECK(error_of(replaced(small_histogram(), "# Max Latencies: 00042", "# Max Latencies: 00009")) ==
        "cyclictest output: overflows are beyond bin 9 but '# Max Latencies:' says 9");
}
