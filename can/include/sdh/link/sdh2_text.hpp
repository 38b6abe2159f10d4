// SPDX-License-Identifier: Apache-2.0
#pragma once
// Numbers and words of the SDH2's ASCII lines, written and read without allocation.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

namespace sdh::sdh2 {

/// Numbers are written with this many decimals (trailing zeros dropped): 0.001° and 0.001 A are
/// finer than the hand resolves. Schunk's library writes 3 for one axis and 6 for all.
constexpr int kWrittenDecimals = 3;
/// Larger magnitudes are refused: nothing the hand takes is near, and fixed notation stays short.
constexpr double kMaxWrittenMagnitude = 1e9;

/// Appends ASCII to a caller's buffer. Once something does not fit (or a number is refused) the
/// writer stays failed and `written()` is 0, so an encoder can write unconditionally and check once.
class TextWriter {
 public:
  explicit TextWriter(std::span<std::uint8_t> out) : out_(out) {}

  void put(char c);
  void put(std::string_view text);
  /// `text` with a–z raised to A–Z: the hand echoes command names in upper case.
  void put_upper(std::string_view text);
  void put_unsigned(unsigned value);
  /// Fixed notation, kWrittenDecimals decimals without trailing zeros, "-0" written as "0".
  /// Fails on NaN, infinities and magnitudes of kMaxWrittenMagnitude or more.
  void put_number(double value);
  /// Several numbers separated by commas.
  void put_numbers(std::span<const double> values);
  /// "(axis)=value\r\n": the end of a single-axis write, and of the hand's reply to one.
  void put_axis_assignment(unsigned axis, double value);

  bool ok() const { return ok_; }
  /// Bytes written, or 0 when anything failed.
  std::size_t written() const { return ok_ ? size_ : 0; }

 private:
  std::span<std::uint8_t> out_;
  std::size_t size_ = 0;
  bool ok_ = true;
};

/// `text` without leading and trailing spaces and tabs.
std::string_view trim_blanks(std::string_view text);

/// The whole of `token` as a finite decimal number ("-90.0", "83", "1e-3"); nullopt for anything
/// else, including "+1", " 1", "1x", "nan" and "inf".
std::optional<double> parse_number(std::string_view token);

/// Comma-separated numbers (blanks around each allowed) into `values`; returns how many, or
/// nullopt when a token is not a number or there are more than values.size().
std::optional<std::size_t> parse_numbers(std::string_view text, std::span<double> values);

/// The parts of a command line or an ASCII reply, `NAME[(axis)][=values]`, blanks allowed around
/// each part. Names are a letter then letters, digits and '_', at most kMaxNameBytes.
struct CommandLine {
  std::string_view name;
  bool has_axis = false;
  std::string_view axis_text;  ///< between the parentheses, unchecked
  bool has_values = false;     ///< there was an '='
  std::string_view values_text;
};
constexpr std::size_t kMaxNameBytes = 16;  // the longest command, "use_fixed_length"

/// Splits `line` into its parts; nullopt when it is not of that shape. With `upper_case_only`,
/// names with a lower-case letter are refused (the hand echoes in upper case).
std::optional<CommandLine> split_command_line(std::string_view line, bool upper_case_only);

/// A one-digit axis index, 0 to kAxisCount − 1, written in parentheses after a command name:
/// parses the text between them.
std::optional<std::uint8_t> parse_axis(std::string_view digits);

}  // namespace sdh::sdh2
