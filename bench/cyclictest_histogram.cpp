// SPDX-License-Identifier: Apache-2.0
#include "cyclictest_histogram.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <optional>
#include <utility>
#include <vector>

namespace sdh::bench {

namespace {

constexpr std::string_view kBlanks = " \t\r";

std::string_view trim(std::string_view text) {
  const std::size_t first = text.find_first_not_of(kBlanks);
  if (first == std::string_view::npos) return {};
  return text.substr(first, text.find_last_not_of(kBlanks) - first + 1);
}

std::vector<std::string_view> words(std::string_view text) {
  std::vector<std::string_view> out;
  for (std::size_t pos = text.find_first_not_of(kBlanks); pos != std::string_view::npos;) {
    const std::size_t end = std::min(text.find_first_of(kBlanks, pos), text.size());
    out.push_back(text.substr(pos, end - pos));
    pos = text.find_first_not_of(kBlanks, end);
  }
  return out;
}

bool parse_count(std::string_view text, std::uint64_t& out) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc{} && end == text.data() + text.size();
}

/// One of the summary lines after the bins, "# Label: value".
struct Summary {
  std::string_view label;
  std::optional<std::uint64_t> value;
};

}  // namespace

CyclictestParse parse_cyclictest_histogram(std::string_view output) {
  std::array<Summary, 5> summaries{{{"Total:", {}},
                                    {"Min Latencies:", {}},
                                    {"Avg Latencies:", {}},
                                    {"Max Latencies:", {}},
                                    {"Histogram Overflows:", {}}}};
  auto& [total, min, avg, max, overflows] = summaries;
  std::vector<std::pair<std::int64_t, std::uint64_t>> filled;  // (bin µs, cycles) of non-empty bins
  std::int64_t last_bin = -1;
  std::uint64_t in_bins = 0;

  int line_number = 0;
  for (std::size_t pos = 0; pos < output.size();) {
    const std::size_t end = std::min(output.find('\n', pos), output.size());
    const std::string_view raw = output.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    const auto fail = [&](const std::string& what) {
      return CyclictestParse{nullptr, "cyclictest output line " + std::to_string(line_number) + ": " + what + ": '" +
                                          std::string(raw) + "'"};
    };
    const std::string_view line = trim(raw);
    if (line.empty()) continue;

    if (line.front() == '#') {
      const std::string_view comment = trim(line.substr(1));
      Summary* summary = nullptr;
      for (Summary& s : summaries) {
        if (comment.starts_with(s.label)) summary = &s;
      }
      if (summary == nullptr) continue;  // "# Histogram", "# Thread 0: ...", cyclictest's notes
      if (summary->value) return fail("a second '# " + std::string(summary->label) + "' line");
      const std::vector<std::string_view> values = words(comment.substr(summary->label.size()));
      if (values.size() > 1) {
        return fail(std::to_string(values.size()) + " threads' figures where one thread ran");
      }
      std::uint64_t value = 0;
      if (values.empty() || !parse_count(values[0], value)) return fail("no count after the label");
      summary->value = value;
      continue;
    }

    const std::vector<std::string_view> columns = words(line);
    if (columns.size() > 2) {
      return fail(std::to_string(columns.size() - 1) + " threads' columns where one thread ran");
    }
    std::uint64_t bin = 0;
    std::uint64_t cycles = 0;
    if (columns.size() != 2 || !parse_count(columns[0], bin) || !parse_count(columns[1], cycles)) {
      return fail("neither a comment nor a bin line 'µs count'");
    }
    if (bin >= static_cast<std::uint64_t>(rt::LatencyHistogram::kBins)) {
      return fail("a bin beyond the " + std::to_string(rt::LatencyHistogram::kBins) + " µs the histogram holds");
    }
    if (static_cast<std::int64_t>(bin) <= last_bin) {
      return fail("a bin out of order, after bin " + std::to_string(last_bin));
    }
    last_bin = static_cast<std::int64_t>(bin);
    in_bins += cycles;
    if (cycles > 0) filled.emplace_back(last_bin, cycles);
  }

  const auto inconsistent = [](const std::string& what) {
    return CyclictestParse{nullptr, "cyclictest output: " + what};
  };
  if (line_number == 0) return inconsistent("empty (cyclictest printed no histogram)");
  for (const Summary& s : summaries) {
    if (!s.value) {
      return inconsistent("no '# " + std::string(s.label) + "' line: not the histogram of cyclictest -h");
    }
  }
  if (last_bin < 0) return inconsistent("no bin lines");
  if (in_bins != *total.value) {
    return inconsistent("the bins hold " + std::to_string(in_bins) + " cycles but '# Total:' says " +
                        std::to_string(*total.value));
  }
  const auto max_us = static_cast<std::int64_t>(*max.value);
  if (!filled.empty() && filled.back().first > max_us) {
    return inconsistent("bin " + std::to_string(filled.back().first) + " has cycles but '# Max Latencies:' says " +
                        std::to_string(max_us));
  }
  if (*overflows.value > 0 && max_us <= last_bin) {
    return inconsistent("overflows are beyond bin " + std::to_string(last_bin) + " but '# Max Latencies:' says " +
                        std::to_string(max_us));
  }

  auto h = std::make_unique<CyclictestHistogram>();
  for (const auto& [bin_us, cycles] : filled) {
    for (std::uint64_t i = 0; i < cycles; ++i) h->latency.record(bin_us * 1000);
  }
  for (std::uint64_t i = 0; i < *overflows.value; ++i) h->latency.record(max_us * 1000);
  h->in_bins = in_bins;
  h->overflows = *overflows.value;
  h->bins = last_bin + 1;
  h->min_us = static_cast<std::int64_t>(*min.value);
  h->avg_us = static_cast<std::int64_t>(*avg.value);
  h->max_us = max_us;
  return {std::move(h), ""};
}

}  // namespace sdh::bench
