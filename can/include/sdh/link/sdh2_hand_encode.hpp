// SPDX-License-Identifier: Apache-2.0
#pragma once
// Hand → host replies, for the emulator and for tests, written into a caller's buffer. Each
// returns the bytes written, or 0 when they do not fit or the reply cannot be made. Lines end in
// "\r\n"; names are in upper case, as the firmware echoes them.

#include "sdh/link/sdh2_binary.hpp"
#include "sdh/link/sdh2_commands.hpp"

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace sdh::sdh2 {

/// Binary response: `code, 30, n, status, 7 × float32 LE` (32 bytes), the first n = values.size()
/// (≤ 7) floats from `values`, the rest 0; with the CRC16 of RS-232 `code, 32, …, crc` (34 bytes).
/// NaN is written as given: the emulator may need to send one to test the host.
std::size_t encode_binary_response(std::span<std::uint8_t> out, Command command, ReturnCode status,
                                   std::span<const double> values, BinaryCrc crc = BinaryCrc::none);

/// `NAME=v0,v1,…\r\n` with up to kMaxValues values, or `NAME\r\n` with none.
std::size_t encode_ascii_reply(std::span<std::uint8_t> out, Command command, std::span<const double> values);

/// `NAME(axis)=v\r\n`.
std::size_t encode_ascii_axis_reply(std::span<std::uint8_t> out, Command command, std::uint8_t axis, double value);

/// `NAME=text\r\n`, e.g. "VER=0.0.3.1\r\n". `text` must be printable ASCII.
std::size_t encode_ascii_text_reply(std::span<std::uint8_t> out, Command command, std::string_view text);

/// `E<n>\r\n` for any code but ok.
std::size_t encode_error_reply(std::span<std::uint8_t> out, ReturnCode code);

/// `@text\r\n`: the firmware's debug output. `text` must be printable ASCII.
std::size_t encode_debug_line(std::span<std::uint8_t> out, std::string_view text);

}  // namespace sdh::sdh2
