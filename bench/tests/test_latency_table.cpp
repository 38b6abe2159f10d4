// SPDX-License-Identifier: Apache-2.0
// The side-by-side table: each histogram's figures in its own column, "-" where a column has
// nothing to say, and percentiles never above the exact maximum.
#include "latency_table.hpp"

#include <catch2/catch.hpp>

#include <sstream>

using namespace sdh::bench;

namespace {

/// The row starting with `label`, its cells split on blanks.
std::vector<std::string> row(const std::string& table, const std::string& label) {
  std::istringstream lines(table);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(label + "  ", 0) != 0) continue;
    std::istringstream cells(line.substr(label.size()));
    std::vector<std::string> out;
    for (std::string cell; cells >> cell;) out.push_back(cell);
    return out;
  }
  FAIL("no row " << label << " in\n" << table);
  return {};
}

using Cells = std::vector<std::string>;

}  // namespace

TEST_CASE("latency table: figures per column, '-' for what a column does not measure") {
  sdh::rt::LatencyHistogram wakeup;
  for (int i = 0; i < 998; ++i) wakeup.record(40'200);  // 40 µs bin
  wakeup.record(90'000);
  wakeup.record(12'000'000);  // beyond the bins
  sdh::rt::LatencyHistogram loop_time;
  for (int i = 0; i < 1000; ++i) loop_time.record(2'500);
  const ThreadSettings fifo{true, 80, true, "1"};
  const std::vector<LatencyColumn> columns = {
      {"wake-up", &wakeup, 3, 5, fifo},
      {"loop time", &loop_time, std::nullopt, std::nullopt, fifo},
      {"cyclictest", nullptr, std::nullopt, std::nullopt, ThreadSettings{false, 0, false, "0-1"}},
  };
  const std::string table = format_latency_table(columns);
  CHECK(table.find("wake-up") != std::string::npos);
  CHECK(row(table, "count") == Cells{"1000", "1000", "-"});
  CHECK(row(table, "p50 µs") == Cells{"41", "3", "-"});
  CHECK(row(table, "p99.9 µs") == Cells{"91", "3", "-"});
  CHECK(row(table, "max µs") == Cells{"12000.0", "2.5", "-"});
  CHECK(row(table, "beyond 10 ms") == Cells{"1", "0", "-"});
  CHECK(row(table, "overruns") == Cells{"3", "-", "-"});
  CHECK(row(table, "skipped periods") == Cells{"5", "-", "-"});
  CHECK(row(table, "SCHED_FIFO") == Cells{"yes,", "80", "yes,", "80", "no"});
  CHECK(row(table, "mlockall") == Cells{"yes", "yes", "no"});
  CHECK(row(table, "CPUs") == Cells{"1", "1", "0-1"});
}

TEST_CASE("latency table: a percentile never reads above the maximum rounded up to 1 µs") {
  // cyclictest's whole-µs latencies sit on bin edges: 1675 µs is in bin 1675, whose upper edge
  // is 1676 µs, above the exact maximum.
  sdh::rt::LatencyHistogram whole_us;
  for (int i = 0; i < 10; ++i) whole_us.record(1'675'000);
  // The loop's own: 7.3 µs in bin 7, upper edge 8 µs, which is also the maximum rounded up.
  sdh::rt::LatencyHistogram fraction;
  for (int i = 0; i < 10; ++i) fraction.record(7'300);
  const std::string table = format_latency_table({{"cyclictest", &whole_us, std::nullopt, std::nullopt, std::nullopt},
                                                  {"loop", &fraction, std::nullopt, std::nullopt, std::nullopt}});
  CHECK(row(table, "p50 µs") == Cells{"1675", "8"});
  CHECK(row(table, "max µs") == Cells{"1675.0", "7.3"});
  CHECK(row(table, "SCHED_FIFO") == Cells{"-", "-"});
}
