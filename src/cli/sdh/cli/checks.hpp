// SPDX-License-Identifier: Apache-2.0
#pragma once
// CLI11 checks for numbers in a range whose messages print the bounds as a person writes them
// ("'2' is not a number in [0, 1]"). CLI11's own Range prints them with std::to_string's six
// decimals, and PositiveNumber and NonNegativeNumber print the largest double: 309 digits.
// Every program's command line uses these; CLI11 names the option in front of the message.

#include <CLI/CLI.hpp>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

namespace sdh::cli {

/// `value` as a person writes it: 0.5, 1000, 1e+06.
inline std::string number_text(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", value);
  return text;
}

/// The whole of `text` as a finite number.
inline bool parse_number(const std::string& text, double& out) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtod(text.c_str(), &end);
  return errno == 0 && end == text.c_str() + text.size() && std::isfinite(out);
}

/// A number from `min` to `max`; `min_open`: above `min`, not `min` itself. An infinite `max`
/// is no upper bound, and is printed as the condition alone ("> 0", ">= 0").
inline CLI::Validator number_in(double min, double max, bool min_open = false) {
  std::string range;
  if (std::isinf(max)) {
    range = std::string(min_open ? "> " : ">= ") + number_text(min);
  } else {
    range = std::string(min_open ? "(" : "[") + number_text(min) + ", " + number_text(max) + "]";
  }
  return CLI::Validator(
      [min, max, min_open, range](std::string& input) {
        double value = 0.0;
        if (parse_number(input, value) && (min_open ? value > min : value >= min) && value <= max) return std::string{};
        return "'" + input + "' is not a number " + (std::isinf(max) ? "" : "in ") + range;
      },
      std::isinf(max) ? "a number " + range : "in " + range);
}

/// A number in [min, max].
inline CLI::Validator range(double min, double max) { return number_in(min, max); }
/// A number above `min`, at most `max`: (min, max].
inline CLI::Validator above(double min, double max = std::numeric_limits<double>::infinity()) {
  return number_in(min, max, true);
}
/// A number of at least `min`.
inline CLI::Validator at_least(double min) { return number_in(min, std::numeric_limits<double>::infinity()); }

}  // namespace sdh::cli
