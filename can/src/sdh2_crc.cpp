// SPDX-License-Identifier: Apache-2.0
#include "sdh/link/sdh2_crc.hpp"

#include <array>

namespace sdh::sdh2 {

namespace {

constexpr std::uint16_t kPolynomial = 0x1021;

// i·x^16 reduced modulo the polynomial, shifting MSB-first: what the update XORs in for the
// byte index i.
constexpr std::uint16_t reduced(std::uint8_t index) {
  unsigned value = unsigned{index} << 8;
  for (int bit = 0; bit < 8; ++bit) value = (value & 0x8000) ? ((value << 1) ^ kPolynomial) : (value << 1);
  return static_cast<std::uint16_t>(value & 0xFFFF);
}

constexpr std::array<std::uint16_t, 256> make_table() {
  std::array<std::uint16_t, 256> table{};
  for (unsigned i = 0; i < 256; ++i) table[i] = reduced(static_cast<std::uint8_t>(i));
  return table;
}

constexpr std::array<std::uint16_t, 256> kTable = make_table();
// The first entries of Schunk's table, and its last.
static_assert(kTable[1] == 0x1021 && kTable[2] == 0x2042 && kTable[16] == 0x1231 && kTable[255] == 0x1EF0);

}  // namespace

std::uint16_t crc16(std::span<const std::uint8_t> bytes, std::uint16_t crc) {
  for (const std::uint8_t byte : bytes) crc = static_cast<std::uint16_t>((crc >> 8) ^ kTable[(crc ^ byte) & 0xFF]);
  return crc;
}

std::uint16_t crc16_bitwise(std::span<const std::uint8_t> bytes, std::uint16_t crc) {
  for (const std::uint8_t byte : bytes) {
    unsigned term = ((crc ^ byte) & 0xFFu) << 8;
    for (int bit = 0; bit < 8; ++bit) term = (term & 0x8000) ? ((term << 1) ^ kPolynomial) : (term << 1);
    crc = static_cast<std::uint16_t>((crc >> 8) ^ (term & 0xFFFF));
  }
  return crc;
}

}  // namespace sdh::sdh2
