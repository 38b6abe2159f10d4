// SPDX-License-Identifier: Apache-2.0
#pragma once
// The DSACON32m's packet checksum. A table built from the CRC-CCITT polynomial 0x1021 in
// MSB-first form, but applied with a right-shifting (LSB-first) update: an unusual mix, and the
// reason no off-the-shelf CRC-16 variant matches it. Initial value 0xFFFF, no final XOR; sent low
// byte first. Check value: ASCII "123456789" gives 0x6EB4.

#include <cstdint>
#include <span>

namespace sdh::dsacon {

constexpr std::uint16_t kCrcInitial = 0xFFFF;

/// The checksum after one more byte.
std::uint16_t crc16_update(std::uint16_t crc, std::uint8_t byte);

/// The checksum of `bytes`, continuing from `crc`.
std::uint16_t crc16(std::span<const std::uint8_t> bytes, std::uint16_t crc = kCrcInitial);

}  // namespace sdh::dsacon
