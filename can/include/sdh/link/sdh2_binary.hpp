#pragma once
// The layout of the SDH2's binary messages on CAN and TCP (no CRC: that is RS232 only), from
// the packed structs of Schunk's library (sdhserial.cpp):
//   request:  cmd_code u8, nb_data_bytes u8, nb_valid_parameters u8, [nb_valid × float32 LE]
//   response: cmd_code u8, nb_data_bytes u8, nb_valid_parameters u8, status_code u8, 7 × float32 LE
// nb_data_bytes counts everything after itself, so a message is 2 + nb_data_bytes bytes long.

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
constexpr std::size_t kWriteRequestBytes = 2 + kWriteRequestDataBytes;          // 31
/// A response always carries 7 floats: the library reads exactly 32 bytes whatever the command,
/// and nb_valid_parameters says how many of them mean something.
constexpr std::uint8_t kResponseDataBytes = 2 + kAxisCount * kFloatBytes;  // 30
constexpr std::size_t kResponseBytes = 2 + kResponseDataBytes;             // 32
/// The longest binary message either way.
constexpr std::size_t kMaxBinaryMessageBytes = kResponseBytes;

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
/// command and a response's status a return code. A response shorter than 32 bytes has not been
/// seen from the firmware, but its length field makes it unambiguous, so it is read.
HeaderCheck check_header(Direction direction, std::span<const std::uint8_t> prefix);

}  // namespace sdh::sdh2
