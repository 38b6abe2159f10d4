// SPDX-License-Identifier: Apache-2.0
#include "latency_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

namespace sdh::bench {

namespace {

constexpr int kLabelWidth = 18;
constexpr int kColumnWidth = 14;

/// Display width of UTF-8 text: its bytes that do not continue a character ("µ" is two).
int display_width(const std::string& text) {
  int width = 0;
  for (const char c : text) width += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  return width;
}

std::string padded(const std::string& text, int width, bool right) {
  const std::string pad(static_cast<std::size_t>(std::max(0, width - display_width(text))), ' ');
  return right ? pad + text : text + pad;
}

std::string number(double value, int decimals) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

std::string yes_no(bool value) { return value ? "yes" : "no"; }

}  // namespace

std::string format_latency_table(const std::vector<LatencyColumn>& columns) {
  std::string table = padded("", kLabelWidth, false);
  for (const LatencyColumn& c : columns) table += padded(c.title, kColumnWidth, true);
  table += '\n';

  // Each row: a label, and the cell of a column, or nothing for "-".
  const auto row = [&](const std::string& label,
                       const std::function<std::optional<std::string>(const LatencyColumn&)>& cell) {
    table += padded(label, kLabelWidth, false);
    for (const LatencyColumn& c : columns) table += padded(cell(c).value_or("-"), kColumnWidth, true);
    table += '\n';
  };
  const auto from_histogram = [](auto read) {
    return [read](const LatencyColumn& c) -> std::optional<std::string> {
      if (c.histogram == nullptr) return std::nullopt;
      return read(*c.histogram);
    };
  };
  // A percentile is its bin's upper edge; a maximum of whole µs (cyclictest's) lies on an edge,
  // so the percentile is bounded by the maximum rounded up instead.
  const auto percentile = [&](double fraction) {
    return from_histogram([fraction](const rt::LatencyHistogram& h) {
      const double max_us = std::ceil(static_cast<double>(h.max_ns()) / 1000.0);
      return number(std::min(h.percentile_us(fraction), max_us), 0);
    });
  };
  const auto count = [](const std::optional<std::uint64_t>& n) -> std::optional<std::string> {
    if (!n) return std::nullopt;
    return std::to_string(*n);
  };
  const auto setting = [](auto read) {
    return [read](const LatencyColumn& c) -> std::optional<std::string> {
      if (!c.settings) return std::nullopt;
      return read(*c.settings);
    };
  };

  row("count", from_histogram([](const rt::LatencyHistogram& h) { return std::to_string(h.count()); }));
  row("p50 µs", percentile(0.5));
  row("p99 µs", percentile(0.99));
  row("p99.9 µs", percentile(0.999));
  row("max µs", from_histogram(
                    [](const rt::LatencyHistogram& h) { return number(static_cast<double>(h.max_ns()) / 1000.0, 1); }));
  const std::string beyond = "beyond " + std::to_string(rt::LatencyHistogram::kBins / 1000) + " ms";
  row(beyond, from_histogram([](const rt::LatencyHistogram& h) { return std::to_string(h.overflow()); }));
  row("overruns", [&](const LatencyColumn& c) { return count(c.overruns); });
  row("skipped periods", [&](const LatencyColumn& c) { return count(c.skipped_periods); });
  row("SCHED_FIFO", setting([](const ThreadSettings& s) {
        return s.fifo ? "yes, " + std::to_string(s.priority) : std::string("no");
      }));
  row("mlockall", setting([](const ThreadSettings& s) { return yes_no(s.memory_locked); }));
  row("CPUs", setting([](const ThreadSettings& s) { return s.cpus.empty() ? std::string("?") : s.cpus; }));
  return table;
}

}  // namespace sdh::bench
