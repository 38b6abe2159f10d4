// SPDX-License-Identifier: Apache-2.0
#pragma once
// The layout of the SDH2's binary messages, from the packed structs of Schunk's library
// (sdhserial.cpp):
//   request:  cmd_code u8, nb_data_bytes u8, nb_valid_parameters u8, [nb_valid × float32 LE], [crc16]
//   response: cmd_code u8, nb_data_bytes u8, nb_valid_parameters u8, status_code u8, 7 × float32 LE, [crc16]
// nb_data_bytes counts everything after itself, so a message is 2 + nb_data_bytes bytes long.
// The CRC16 (sdh2_crc.hpp, low byte first) is there on RS-232 only, in both directions, and
// nb_data_bytes counts its two bytes: a read request is then 5 bytes, a write 33, a response 34.
// On CAN and TCP there is none. A link either carries it on every binary message or on none, so
// the reader is told which (BinaryCrc) rather than guessing from the length.

#include "sdh/link/sdh2_commands.hpp"

#include <cstddef>
#include <cstdint>
#include <span>

namespace sdh::sdh2 {

constexpr std::size_t kFloatBytes = 4;
/// A read request: no parameters, nb_data_bytes = 1 (just nb_valid_parameters = 0).
constexpr std::uint8_t kReadRequestDataBytes = 1;
constexpr std::size_t kReadRequestBytes = 3;
/// A write request: all 7 values, always (firmware 0.0.2.16 zeroes the axes a partial write omits).
constexpr std::uint8_t kWriteRequestDataBytes = 1 + kAxisCount * kFloatBytes;  // 29
constexpr std::size_t kWriteRequestBytes = 2 + kWriteRequestDataBytes;         // 31
/// A response always carries 7 floats: the library reads exactly 32 bytes whatever the command,
/// and nb_valid_parameters says how many of them mean something.
constexpr std::uint8_t kResponseDataBytes = 2 + kAxisCount * kFloatBytes;  // 30
constexpr std::size_t kResponseBytes = 2 + kResponseDataBytes;             // 32
/// Whether a link's binary messages end in a CRC16: on RS-232 they do, on CAN and TCP not.
enum class BinaryCrc : std::uint8_t { none, crc16 };
/// The bytes the CRC adds to a binary message on such a link.
constexpr std::size_t crc_bytes(BinaryCrc crc) { return crc == BinaryCrc::crc16 ? 2 : 0; }
/// The longest binary message either way, with its CRC.
constexpr std::size_t kMaxBinaryMessageBytes = kResponseBytes + 2;

/// Appends the CRC16 to the CRC-less message in out[0…length): nb_data_bytes grows by 2 and the
/// checksum of the message so changed follows it. Returns the new length, or 0 when `out` has no
/// room or out[0…length) is no message (shorter than its header).
std::size_t append_crc(std::span<std::uint8_t> out, std::size_t length);

/// Whether the last two bytes of `message` are the CRC16 of the bytes before them.
bool crc_matches(std::span<const std::uint8_t> message);
/// The CRC16 `message` carries in its last two bytes (0 when it has fewer than two).
std::uint16_t carried_crc(std::span<const std::uint8_t> message);

void put_float_le(std::span<std::uint8_t, kFloatBytes> out, float value);
float get_float_le(std::span<const std::uint8_t, kFloatBytes> bytes);

/// Which side's messages a byte stream carries.
enum class Direction : std::uint8_t {
  to_hand,  ///< requests
  to_host,  ///< responses
};

/// What the first bytes of a binary message say about it.
struct HeaderCheck {
  enum class Verdict : std::uint8_t {
    need_more,  ///< consistent so far; the header is not complete yet
    invalid,    ///< cannot be a message of this direction
    complete,   ///< a valid header: the message is `length` bytes
  };
  Verdict verdict = Verdict::need_more;
  std::size_t length = 0;
};

/// Checks the header at the front of `prefix` (any number of bytes, first ≥ 128), field by field
/// as far as the bytes go, so a bad header is rejected as early as possible. A request has
/// nb_data_bytes = 1 + 4k and a response 2 + 4k, k ≤ 7 values, nb_valid ≤ k; the code must be a
/// command and a response's status a return code; with `crc` each has 2 more. A response shorter
/// than 32 bytes (34 with the CRC) has not been seen from the firmware, but its length field makes
/// it unambiguous, so it is read. The CRC itself is not checked here: the whole message is needed.
HeaderCheck check_header(Direction direction, std::span<const std::uint8_t> prefix, BinaryCrc crc = BinaryCrc::none);

}  // namespace sdh::sdh2
