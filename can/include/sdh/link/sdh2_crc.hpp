// SPDX-License-Identifier: Apache-2.0
#pragma once
// The CRC16 the SDH2 appends to its binary messages on RS-232 (CAN and TCP carry none). Schunk's
// library says it is the DSACON32m's checksum (crc.h: the SDH's class is the DSACON32m's, kept
// apart "to simplify future changes"), so it is kept apart here too: a table from the CRC-CCITT
// polynomial x^16 + x^12 + x^5 + 1 (0x1021) in MSB-first form, applied with a right-shifting
// update, crc' = (crc >> 8) ^ table[(crc ^ byte) & 0xFF]; initial value 0xFFFF, no final XOR,
// sent low byte first. It covers the whole message before it, from cmd_code on, with
// nb_data_bytes already counting its two bytes.

#include <cstddef>
#include <cstdint>
#include <span>

namespace sdh::sdh2 {

constexpr std::uint16_t kCrcInitial = 0xFFFF;
constexpr std::size_t kCrcBytes = 2;

/// The checksum of `bytes`, continuing from `crc`: table-driven, for the links.
std::uint16_t crc16(std::span<const std::uint8_t> bytes, std::uint16_t crc = kCrcInitial);

/// The same checksum bit by bit from the polynomial, without a table: the definition the table
/// is checked against.
std::uint16_t crc16_bitwise(std::span<const std::uint8_t> bytes, std::uint16_t crc = kCrcInitial);

}  // namespace sdh::sdh2
