// SPDX-License-Identifier: Apache-2.0
// The DSACON32m checksum, against values computed outside this code base (python3, from the
// reference's rule).
#include "sdh/link/dsacon_crc.hpp"

#include "test_dsacon_support.hpp"

#include <catch2/catch.hpp>

#include <string_view>

using namespace sdh::dsacon;
using dsacon_test::hex;

TEST_CASE("the check value of ASCII 123456789 is 0x6EB4", "[dsacon][crc]") {
  constexpr std::string_view text = "123456789";
  const std::vector<std::uint8_t> bytes(text.begin(), text.end());
  CHECK(crc16(bytes) == 0x6EB4);
}

TEST_CASE("the stop push packet's CRC covers command, both length bytes and the payload", "[dsacon][crc]") {
  // aa aa aa | 03 | 03 00 | 01 00 00 | 2f 6a
  CHECK(crc16(hex("03 03 00 01 00 00")) == 0x6A2F);
  // Neither the payload alone nor the length and payload give it.
  CHECK(crc16(hex("01 00 00")) != 0x6A2F);
  CHECK(crc16(hex("03 00 01 00 00")) != 0x6A2F);
}

TEST_CASE("the empty input leaves the initial value, and crc16 continues from a given value", "[dsacon][crc]") {
  CHECK(crc16({}) == 0xFFFF);
  const auto all = hex("03 03 00 01 00 00");
  const std::uint16_t first = crc16(std::span(all).first(2));
  CHECK(crc16(std::span(all).subspan(2), first) == 0x6A2F);
  std::uint16_t byte_by_byte = kCrcInitial;
  for (const std::uint8_t b : all) byte_by_byte = crc16_update(byte_by_byte, b);
  CHECK(byte_by_byte == 0x6A2F);
}

TEST_CASE("single bytes from the initial value match the independent table", "[dsacon][crc]") {
  // python3: crc([b]) for b in 0x00, 0x01, 0xAA, 0xFF with the reference's rule.
  CHECK(crc16(hex("00")) == 0x1E0F);
  CHECK(crc16(hex("01")) == 0x0E2E);
  CHECK(crc16(hex("aa")) == 0x0AAF);
  CHECK(crc16(hex("ff")) == 0x00FF);
}
