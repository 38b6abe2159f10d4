// SPDX-License-Identifier: Apache-2.0
// Numbers and command-line parts of the SDH2's ASCII lines.
#include "sdh/link/sdh2_text.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

using namespace sdh::sdh2;
using Catch::Detail::Approx;

namespace {
std::string written(double value) {
  std::array<std::uint8_t, 32> out{};
  TextWriter w(out);
  w.put_number(value);
  return {reinterpret_cast<const char*>(out.data()), w.written()};
}
}  // namespace

TEST_CASE("numbers are written in fixed notation with at most three decimals", "[sdh2][text]") {
  CHECK(written(0.0) == "0");
  CHECK(written(-10.0) == "-10");
  CHECK(written(12.5) == "12.5");
  CHECK(written(0.1) == "0.1");
  CHECK(written(-90.0) == "-90");
  CHECK(written(83.123456) == "83.123");
  CHECK(written(0.0015) == "0.002");
  CHECK(written(1e-7) == "0");
  CHECK(written(-1e-7) == "0");  // not "-0"
  CHECK(written(-0.0) == "0");
  CHECK(written(123456789.0) == "123456789");
  CHECK(written(1e8) == "100000000");
}

TEST_CASE("numbers the hand must not see are refused", "[sdh2][text]") {
  CHECK(written(std::nan("")).empty());
  CHECK(written(std::numeric_limits<double>::infinity()).empty());
  CHECK(written(-std::numeric_limits<double>::infinity()).empty());
  CHECK(written(1e9).empty());
  CHECK(written(-1e9).empty());
}

TEST_CASE("a writer that runs out of room writes nothing", "[sdh2][text]") {
  std::array<std::uint8_t, 4> out{};
  TextWriter w(out);
  w.put("vlim");
  CHECK(w.written() == 4);
  w.put('\r');
  CHECK_FALSE(w.ok());
  CHECK(w.written() == 0);
  w.put("x");  // stays failed
  CHECK(w.written() == 0);
}

TEST_CASE("put_upper raises only letters", "[sdh2][text]") {
  std::array<std::uint8_t, 16> out{};
  TextWriter w(out);
  w.put_upper("p_min(3)");
  CHECK(std::string(reinterpret_cast<const char*>(out.data()), w.written()) == "P_MIN(3)");
}

TEST_CASE("a number is the whole token and finite", "[sdh2][text]") {
  CHECK(parse_number("83") == Approx(83.0));
  CHECK(parse_number("-90.0") == Approx(-90.0));
  CHECK(parse_number("0.5") == Approx(0.5));
  CHECK(parse_number("1e-3") == Approx(0.001));
  CHECK_FALSE(parse_number("").has_value());
  CHECK_FALSE(parse_number("+1").has_value());
  CHECK_FALSE(parse_number(" 1").has_value());
  CHECK_FALSE(parse_number("1x").has_value());
  CHECK_FALSE(parse_number("0.0.3.1").has_value());
  CHECK_FALSE(parse_number("nan").has_value());
  CHECK_FALSE(parse_number("inf").has_value());
  CHECK_FALSE(parse_number("1e999").has_value());
  CHECK_FALSE(parse_number("-").has_value());
}

TEST_CASE("comma-separated numbers, blanks allowed, at most as many as there is room for", "[sdh2][text]") {
  std::array<double, 9> values{};
  CHECK(parse_numbers("83,140,200", values) == 3u);
  CHECK(values[0] == 83.0);
  CHECK(values[2] == 200.0);
  CHECK(parse_numbers(" 1 , -2.5\t,3 ", values) == 3u);
  CHECK(values[1] == -2.5);
  CHECK(parse_numbers("4.51", values) == 1u);
  CHECK(parse_numbers("1,2,3,4,5,6,7,8,9", values) == 9u);
  CHECK_FALSE(parse_numbers("1,2,3,4,5,6,7,8,9,10", values).has_value());
  CHECK_FALSE(parse_numbers("", values).has_value());
  CHECK_FALSE(parse_numbers("1,,2", values).has_value());
  CHECK_FALSE(parse_numbers("1,2,", values).has_value());
  CHECK_FALSE(parse_numbers("1;2", values).has_value());
}

TEST_CASE("command lines split into name, axis and values", "[sdh2][text]") {
  auto parts = split_command_line("P(3)=12.5", true);
  REQUIRE(parts.has_value());
  CHECK(parts->name == "P");
  CHECK(parts->has_axis);
  CHECK(parts->axis_text == "3");
  CHECK(parts->has_values);
  CHECK(parts->values_text == "12.5");

  parts = split_command_line("  VLIM = 1,2 ", true);
  REQUIRE(parts.has_value());
  CHECK(parts->name == "VLIM");
  CHECK_FALSE(parts->has_axis);
  CHECK(parts->values_text == "1,2");

  parts = split_command_line("ver", false);
  REQUIRE(parts.has_value());
  CHECK(parts->name == "ver");
  CHECK_FALSE(parts->has_values);

  parts = split_command_line("P_MIN=", true);
  REQUIRE(parts.has_value());
  CHECK(parts->has_values);
  CHECK(parts->values_text.empty());

  CHECK_FALSE(split_command_line("ver", true).has_value());  // lower case refused for replies
  CHECK_FALSE(split_command_line("=1", false).has_value());
  CHECK_FALSE(split_command_line("3P=1", false).has_value());
  CHECK_FALSE(split_command_line("P(3=1", false).has_value());
  CHECK_FALSE(split_command_line("P 1", false).has_value());
  CHECK_FALSE(split_command_line("ABCDEFGHIJKLMNOPQ", true).has_value());  // 17 characters
  CHECK(split_command_line("USE_FIXED_LENGTH", true).has_value());         // 16
}

TEST_CASE("an axis is one digit below 7", "[sdh2][text]") {
  CHECK(parse_axis("0") == std::uint8_t{0});
  CHECK(parse_axis("6") == std::uint8_t{6});
  CHECK_FALSE(parse_axis("7").has_value());
  CHECK_FALSE(parse_axis("").has_value());
  CHECK_FALSE(parse_axis("03").has_value());
  CHECK_FALSE(parse_axis("-1").has_value());
  CHECK_FALSE(parse_axis("a").has_value());
}
