// SPDX-License-Identifier: Apache-2.0
// Host → hand requests against bytes written by hand from the protocol reference.
#include "sdh/link/sdh2_encode.hpp"

#include "bytes.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

using namespace sdh::sdh2;
using namespace sdh::test;

namespace {

std::array<std::uint8_t, 256> buffer{};

std::vector<std::uint8_t> used(std::size_t n) { return {buffer.begin(), buffer.begin() + static_cast<long>(n)}; }

const std::array<double, 7> kWorkedExample{0, -10, 10, -10, 10, -10, 10};

}  // namespace

TEST_CASE("a binary read is code, 1, 0", "[sdh2][encode]") {
  CHECK(used(encode_binary_read(buffer, Command::pos)) == hex("83 01 00"));
  CHECK(used(encode_binary_read(buffer, Command::state)) == hex("84 01 00"));
  CHECK(used(encode_binary_read(buffer, Command::power)) == hex("a4 01 00"));
  // M and STOP carry no parameters either (the library sends them in ASCII).
  CHECK(used(encode_binary_read(buffer, Command::m)) == hex("87 01 00"));
  CHECK(used(encode_binary_read(buffer, Command::stop)) == hex("88 01 00"));
}

TEST_CASE("a binary write of all axes is the reference's worked example", "[sdh2][encode]") {
  // p = [0, -10, 10, -10, 10, -10, 10]: 85 1d 07, then 7 float32 little-endian.
  const auto expected = hex("85 1d 07 00000000 000020c1 00002041 000020c1 00002041 000020c1 00002041");
  REQUIRE(expected.size() == 31);
  CHECK(used(encode_binary_write(buffer, Command::p, kWorkedExample)) == expected);
}

TEST_CASE("binary writes of other commands and values", "[sdh2][encode]") {
  // v = 1, -1, 0.5, 2, 90, -90, 12.5 °/s
  const std::array<double, 7> v{1, -1, 0.5, 2, 90, -90, 12.5};
  CHECK(used(encode_binary_write(buffer, Command::v, v)) ==
        hex("80 1d 07 0000803f 000080bf 0000003f 00000040 0000b442 0000b4c2 00004841"));
  const std::array<double, 7> on{1, 1, 1, 1, 1, 1, 1};
  CHECK(used(encode_binary_write(buffer, Command::power, on)) ==
        hex("a4 1d 07 0000803f 0000803f 0000803f 0000803f 0000803f 0000803f 0000803f"));
}

TEST_CASE("binary writes refuse values that are not finite floats", "[sdh2][encode]") {
  std::array<double, 7> values = kWorkedExample;
  values[3] = std::nan("");
  CHECK(encode_binary_write(buffer, Command::p, values) == 0);
  values[3] = std::numeric_limits<double>::infinity();
  CHECK(encode_binary_write(buffer, Command::p, values) == 0);
  values[3] = 1e39;  // beyond float: would arrive as infinity
  CHECK(encode_binary_write(buffer, Command::p, values) == 0);
}

TEST_CASE("binary requests that do not fit write nothing", "[sdh2][encode]") {
  std::array<std::uint8_t, 30> short_buffer{};
  CHECK(encode_binary_write(short_buffer, Command::p, kWorkedExample) == 0);
  std::array<std::uint8_t, 31> exact{};
  CHECK(encode_binary_write(exact, Command::p, kWorkedExample) == 31);
  std::array<std::uint8_t, 2> tiny{};
  CHECK(encode_binary_read(tiny, Command::pos) == 0);
  CHECK(encode_binary_read(buffer, static_cast<Command>(200)) == 0);
}

TEST_CASE("ASCII reads are the lower-case name and CR LF", "[sdh2][encode]") {
  const struct {
    Command command;
    const char* line;
  } cases[] = {
      {Command::ver, "ver\r\n"},         {Command::ver_date, "ver_date\r\n"},
      {Command::id, "id\r\n"},           {Command::sn, "sn\r\n"},
      {Command::numaxis, "numaxis\r\n"}, {Command::vlim, "vlim\r\n"},
      {Command::alim, "alim\r\n"},       {Command::p_min, "p_min\r\n"},
      {Command::p_max, "p_max\r\n"},     {Command::con, "con\r\n"},
      {Command::vp, "vp\r\n"},           {Command::m, "m\r\n"},
      {Command::stop, "stop\r\n"},       {Command::temp, "temp\r\n"},
      {Command::power, "power\r\n"},     {Command::p, "p\r\n"},
      {Command::pos, "pos\r\n"},         {Command::state, "state\r\n"},
  };
  for (const auto& c : cases) {
    INFO(c.line);
    CHECK(used(encode_ascii_read(buffer, c.command)) == ascii(c.line));
  }
}

TEST_CASE("ASCII writes list the values after the name", "[sdh2][encode]") {
  CHECK(used(encode_ascii_write(buffer, Command::p, kWorkedExample)) == ascii("p=0,-10,10,-10,10,-10,10\r\n"));
  const std::array<double, 7> off{0, 0, 0, 0, 0, 0, 0};
  CHECK(used(encode_ascii_write(buffer, Command::power, off)) == ascii("power=0,0,0,0,0,0,0\r\n"));
  const std::array<double, 1> one{1};
  CHECK(used(encode_ascii_write(buffer, Command::con, one)) == ascii("con=1\r\n"));
  const std::array<double, 1> ramp{1};
  CHECK(used(encode_ascii_write(buffer, Command::vp, ramp)) == ascii("vp=1\r\n"));
  const std::array<double, 7> currents{0.5, 0.25, 0.125, 0.1, 0.2, 0.05, 1};
  CHECK(used(encode_ascii_write(buffer, Command::ilim, currents)) == ascii("ilim=0.5,0.25,0.125,0.1,0.2,0.05,1\r\n"));
  const std::array<double, 7> fine{1.23456, -0.0001, 45.5, 0, 0, 0, 0};
  CHECK(used(encode_ascii_write(buffer, Command::p, fine)) == ascii("p=1.235,0,45.5,0,0,0,0\r\n"));
}

TEST_CASE("ASCII writes refuse no values, too many, and non-finite ones", "[sdh2][encode]") {
  CHECK(encode_ascii_write(buffer, Command::p, std::span<const double>{}) == 0);
  const std::array<double, 10> ten{};
  CHECK(encode_ascii_write(buffer, Command::p, ten) == 0);
  std::array<double, 7> values = kWorkedExample;
  values[6] = std::nan("");
  CHECK(encode_ascii_write(buffer, Command::p, values) == 0);
  std::array<std::uint8_t, 10> short_buffer{};
  CHECK(encode_ascii_write(short_buffer, Command::p, kWorkedExample) == 0);
}

TEST_CASE("ASCII single-axis reads and writes", "[sdh2][encode]") {
  CHECK(used(encode_ascii_axis_read(buffer, Command::p, 3)) == ascii("p(3)\r\n"));
  CHECK(used(encode_ascii_axis_write(buffer, Command::p, 3, 12.5)) == ascii("p(3)=12.5\r\n"));
  CHECK(used(encode_ascii_axis_write(buffer, Command::ilim, 0, 0.5)) == ascii("ilim(0)=0.5\r\n"));
  CHECK(used(encode_ascii_axis_read(buffer, Command::pos, 6)) == ascii("pos(6)\r\n"));
  CHECK(encode_ascii_axis_read(buffer, Command::p, 7) == 0);
  CHECK(encode_ascii_axis_write(buffer, Command::p, 7, 1.0) == 0);
  CHECK(encode_ascii_axis_write(buffer, Command::p, 1, std::nan("")) == 0);
}

TEST_CASE("the resync string is blank CR LF", "[sdh2][encode]") {
  CHECK(used(encode_resync(buffer)) == hex("20 0d 0a"));
  std::array<std::uint8_t, 2> tiny{};
  CHECK(encode_resync(tiny) == 0);
}
