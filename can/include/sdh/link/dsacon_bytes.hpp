// SPDX-License-Identifier: Apache-2.0
#pragma once
// Little-endian field access for the DSACON32m's packets: every multi-byte field on the wire is
// little-endian, floats are IEEE-754 binary32. Callers check lengths before reading.

#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>

namespace sdh::dsacon {

inline std::uint16_t get_u16(std::span<const std::uint8_t> bytes, std::size_t at) {
  return static_cast<std::uint16_t>(bytes[at] | (bytes[at + 1] << 8));
}

inline std::uint32_t get_u32(std::span<const std::uint8_t> bytes, std::size_t at) {
  return static_cast<std::uint32_t>(bytes[at]) | (static_cast<std::uint32_t>(bytes[at + 1]) << 8) |
         (static_cast<std::uint32_t>(bytes[at + 2]) << 16) | (static_cast<std::uint32_t>(bytes[at + 3]) << 24);
}

inline float get_f32(std::span<const std::uint8_t> bytes, std::size_t at) {
  return std::bit_cast<float>(get_u32(bytes, at));
}

inline void put_u16(std::span<std::uint8_t> bytes, std::size_t at, std::uint16_t value) {
  bytes[at] = static_cast<std::uint8_t>(value & 0xFF);
  bytes[at + 1] = static_cast<std::uint8_t>(value >> 8);
}

inline void put_u32(std::span<std::uint8_t> bytes, std::size_t at, std::uint32_t value) {
  for (std::size_t i = 0; i < 4; ++i) bytes[at + i] = static_cast<std::uint8_t>((value >> (8 * i)) & 0xFF);
}

inline void put_f32(std::span<std::uint8_t> bytes, std::size_t at, float value) {
  put_u32(bytes, at, std::bit_cast<std::uint32_t>(value));
}

}  // namespace sdh::dsacon
