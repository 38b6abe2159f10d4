// SPDX-License-Identifier: Apache-2.0
#pragma once
// Host → hand requests, written into a caller's buffer. Each returns the bytes written, or 0 when
// they do not fit or the request cannot be made (an axis out of range, a value that is not a
// finite number: the hand must never be sent NaN as a target).

#include "sdh/link/sdh2_binary.hpp"
#include "sdh/link/sdh2_commands.hpp"

#include <cstddef>
#include <cstdint>
#include <span>

namespace sdh::sdh2 {

/// Binary read: `code, 1, 0` (3 bytes); with the CRC16 of RS-232 `code, 3, 0, crc` (5 bytes).
/// Also what a binary `m` or `stop` would be, though Schunk's library sends those two in ASCII
/// (their reply, the move's duration, is ASCII).
std::size_t encode_binary_read(std::span<std::uint8_t> out, Command command, BinaryCrc crc = BinaryCrc::none);

/// Binary write of all axes: `code, 29, 7, 7 × float32 LE` (31 bytes); with the CRC16
/// `code, 31, 7, 7 × float32 LE, crc` (33 bytes).
std::size_t encode_binary_write(std::span<std::uint8_t> out, Command command,
                                std::span<const double, kAxisCount> values, BinaryCrc crc = BinaryCrc::none);

/// `name\r\n`, e.g. "vlim\r\n".
std::size_t encode_ascii_read(std::span<std::uint8_t> out, Command command);

/// `name=v0,v1,...\r\n` with 1 to kMaxValues values: all axes ("p=0,-10,10,-10,10,-10,10\r\n")
/// or a setting ("con=1\r\n").
std::size_t encode_ascii_write(std::span<std::uint8_t> out, Command command, std::span<const double> values);

/// `name(axis)\r\n`, e.g. "p(3)\r\n".
std::size_t encode_ascii_axis_read(std::span<std::uint8_t> out, Command command, std::uint8_t axis);

/// `name(axis)=v\r\n`, e.g. "p(3)=12.5\r\n".
std::size_t encode_ascii_axis_write(std::span<std::uint8_t> out, Command command, std::uint8_t axis, double value);

constexpr std::size_t kResyncBytes = 3;
/// " \r\n": ends whatever command the hand may have half received (a crashed client's tail).
std::size_t encode_resync(std::span<std::uint8_t> out);

}  // namespace sdh::sdh2
