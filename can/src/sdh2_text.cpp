// SPDX-License-Identifier: Apache-2.0
#include "sdh/link/sdh2_text.hpp"

#include "sdh/link/sdh2_commands.hpp"

#include <array>
#include <charconv>
#include <cmath>

namespace sdh::sdh2 {

void TextWriter::put(char c) {
  if (!ok_ || size_ >= out_.size()) {
    ok_ = false;
    return;
  }
  out_[size_++] = static_cast<std::uint8_t>(c);
}

void TextWriter::put(std::string_view text) {
  for (const char c : text) put(c);
}

void TextWriter::put_upper(std::string_view text) {
  for (const char c : text) put((c >= 'a' && c <= 'z') ? static_cast<char>(c - 'a' + 'A') : c);
}

void TextWriter::put_unsigned(unsigned value) {
  std::array<char, 16> digits{};
  const auto [end, error] = std::to_chars(digits.data(), digits.data() + digits.size(), value);
  if (error != std::errc{}) {
    ok_ = false;
    return;
  }
  put(std::string_view(digits.data(), static_cast<std::size_t>(end - digits.data())));
}

void TextWriter::put_number(double value) {
  if (!std::isfinite(value) || std::abs(value) >= kMaxWrittenMagnitude) {
    ok_ = false;
    return;
  }
  std::array<char, 32> digits{};
  const auto [end, error] =
      std::to_chars(digits.data(), digits.data() + digits.size(), value, std::chars_format::fixed, kWrittenDecimals);
  if (error != std::errc{}) {
    ok_ = false;
    return;
  }
  std::string_view text(digits.data(), static_cast<std::size_t>(end - digits.data()));
  // Fixed notation always has the decimal point here, so trimming stops at it.
  while (text.back() == '0') text.remove_suffix(1);
  if (text.back() == '.') text.remove_suffix(1);
  // A small negative value rounds to "-0"; the hand has no use for the sign of zero.
  if (text == "-0") text = "0";
  put(text);
}

void TextWriter::put_numbers(std::span<const double> values) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) put(',');
    put_number(values[i]);
  }
}

void TextWriter::put_axis_assignment(unsigned axis, double value) {
  put('(');
  put_unsigned(axis);
  put(")=");
  put_number(value);
  put("\r\n");
}

std::string_view trim_blanks(std::string_view text) {
  const auto blank = [](char c) { return c == ' ' || c == '\t'; };
  while (!text.empty() && blank(text.front())) text.remove_prefix(1);
  while (!text.empty() && blank(text.back())) text.remove_suffix(1);
  return text;
}

std::optional<double> parse_number(std::string_view token) {
  if (token.empty()) return std::nullopt;
  double value = 0.0;
  const char* const end = token.data() + token.size();
  const auto [stop, error] = std::from_chars(token.data(), end, value);
  if (error != std::errc{} || stop != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<std::size_t> parse_numbers(std::string_view text, std::span<double> values) {
  std::size_t count = 0;
  while (true) {
    const std::size_t comma = text.find(',');
    const std::string_view token = trim_blanks(text.substr(0, comma));
    if (count >= values.size()) return std::nullopt;
    const std::optional<double> value = parse_number(token);
    if (!value) return std::nullopt;
    values[count++] = *value;
    if (comma == std::string_view::npos) return count;
    text.remove_prefix(comma + 1);
  }
}

std::optional<CommandLine> split_command_line(std::string_view line, bool upper_case_only) {
  const auto upper = [](char c) { return c >= 'A' && c <= 'Z'; };
  const auto lower = [](char c) { return c >= 'a' && c <= 'z'; };
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  const auto letter = [&](char c) { return upper(c) || (!upper_case_only && lower(c)); };

  line = trim_blanks(line);
  std::size_t length = 0;
  while (length < line.size() && (letter(line[length]) || digit(line[length]) || line[length] == '_')) ++length;
  if (length == 0 || length > kMaxNameBytes || !letter(line[0])) return std::nullopt;
  CommandLine parts;
  parts.name = line.substr(0, length);
  std::string_view rest = trim_blanks(line.substr(length));
  if (!rest.empty() && rest.front() == '(') {
    const std::size_t close = rest.find(')');
    if (close == std::string_view::npos) return std::nullopt;
    parts.has_axis = true;
    parts.axis_text = trim_blanks(rest.substr(1, close - 1));
    rest = trim_blanks(rest.substr(close + 1));
  }
  if (rest.empty()) return parts;
  if (rest.front() != '=') return std::nullopt;
  parts.has_values = true;
  parts.values_text = trim_blanks(rest.substr(1));
  return parts;
}

std::optional<std::uint8_t> parse_axis(std::string_view digits) {
  if (digits.size() != 1 || digits[0] < '0' || digits[0] >= static_cast<char>('0' + kAxisCount)) return std::nullopt;
  return static_cast<std::uint8_t>(digits[0] - '0');
}

}  // namespace sdh::sdh2
