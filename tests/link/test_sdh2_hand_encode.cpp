// SPDX-License-Identifier: Apache-2.0
// Hand → host replies against bytes written by hand from the protocol reference.
#include "sdh/link/sdh2_hand_encode.hpp"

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

}  // namespace

TEST_CASE("a binary response is code, 30, valid count, status and always 7 floats", "[sdh2][hand_encode]") {
  const std::array<double, 7> angles{0, -10, 10, -10, 10, -10, 10};
  CHECK(used(encode_binary_response(buffer, Command::pos, ReturnCode::ok, angles)) ==
        hex("83 1e 07 00 00000000 000020c1 00002041 000020c1 00002041 000020c1 00002041"));
  const std::array<double, 2> two{1, -1};
  CHECK(used(encode_binary_response(buffer, Command::vel, ReturnCode::ok, two)) ==
        hex("81 1e 02 00 0000803f 000080bf 00000000 00000000 00000000 00000000 00000000"));
  CHECK(used(encode_binary_response(buffer, Command::p, ReturnCode::range_error, {})) ==
        hex("85 1e 00 18 00000000 00000000 00000000 00000000 00000000 00000000 00000000"));
}

TEST_CASE("a binary response can carry NaN and infinity for testing the host", "[sdh2][hand_encode]") {
  const std::array<double, 3> odd{std::nan(""), std::numeric_limits<double>::infinity(), 1e300};
  CHECK(used(encode_binary_response(buffer, Command::pos, ReturnCode::ok, odd)) ==
        hex("83 1e 03 00 0000c07f 0000807f 0000807f 00000000 00000000 00000000 00000000"));
}

TEST_CASE("binary responses refuse what cannot be sent", "[sdh2][hand_encode]") {
  const std::array<double, 8> eight{};
  CHECK(encode_binary_response(buffer, Command::pos, ReturnCode::ok, eight) == 0);
  CHECK(encode_binary_response(buffer, Command::pos, static_cast<ReturnCode>(37), {}) == 0);
  CHECK(encode_binary_response(buffer, static_cast<Command>(127), ReturnCode::ok, {}) == 0);
  std::array<std::uint8_t, 31> short_buffer{};
  CHECK(encode_binary_response(short_buffer, Command::pos, ReturnCode::ok, {}) == 0);
}

TEST_CASE("ASCII replies echo the name in upper case", "[sdh2][hand_encode]") {
  const std::array<double, 7> vlim{83, 140, 200, 140, 200, 140, 200};
  CHECK(used(encode_ascii_reply(buffer, Command::vlim, vlim)) == ascii("VLIM=83,140,200,140,200,140,200\r\n"));
  const std::array<double, 7> p_min{0, -90, -90, -90, -90, -90, -90};
  CHECK(used(encode_ascii_reply(buffer, Command::p_min, p_min)) == ascii("P_MIN=0,-90,-90,-90,-90,-90,-90\r\n"));
  const std::array<double, 1> duration{4.51};
  CHECK(used(encode_ascii_reply(buffer, Command::m, duration)) == ascii("M=4.51\r\n"));
  CHECK(used(encode_ascii_reply(buffer, Command::stop, {})) == ascii("STOP\r\n"));
  const std::array<double, 9> temp{38.5, 37.2, 36.9, 38, 37.7, 37.1, 36.5, 45.2, 40.1};
  CHECK(used(encode_ascii_reply(buffer, Command::temp, temp)) ==
        ascii("TEMP=38.5,37.2,36.9,38,37.7,37.1,36.5,45.2,40.1\r\n"));
  const std::array<double, 10> ten{};
  CHECK(encode_ascii_reply(buffer, Command::temp, ten) == 0);
  const std::array<double, 1> nan{std::nan("")};
  CHECK(encode_ascii_reply(buffer, Command::m, nan) == 0);
}

TEST_CASE("single-axis, text, error and debug replies", "[sdh2][hand_encode]") {
  CHECK(used(encode_ascii_axis_reply(buffer, Command::p, 3, 12.5)) == ascii("P(3)=12.5\r\n"));
  CHECK(encode_ascii_axis_reply(buffer, Command::p, 7, 12.5) == 0);
  CHECK(used(encode_ascii_text_reply(buffer, Command::ver, "0.0.3.1")) == ascii("VER=0.0.3.1\r\n"));
  CHECK(encode_ascii_text_reply(buffer, Command::ver, "a\nb") == 0);
  CHECK(used(encode_error_reply(buffer, ReturnCode::cmd_unknown)) == ascii("E13\r\n"));
  CHECK(used(encode_error_reply(buffer, ReturnCode::range_error)) == ascii("E24\r\n"));
  CHECK(used(encode_error_reply(buffer, ReturnCode::not_available)) == ascii("E1\r\n"));
  CHECK(encode_error_reply(buffer, ReturnCode::ok) == 0);
  CHECK(used(encode_debug_line(buffer, "Enabling all axis")) == ascii("@Enabling all axis\r\n"));
  CHECK(encode_debug_line(buffer, "\x01") == 0);
  std::array<std::uint8_t, 4> tiny{};
  CHECK(encode_error_reply(tiny, ReturnCode::range_error) == 0);
}
