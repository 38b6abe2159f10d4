// SPDX-License-Identifier: Apache-2.0
#include "sdh/link/sdh2_hand_encode.hpp"

#include "sdh/link/sdh2_binary.hpp"
#include "sdh/link/sdh2_text.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sdh::sdh2 {

namespace {

bool valid(Command command) { return is_command_code(static_cast<std::uint8_t>(command)); }

bool printable(std::string_view text) {
  return std::all_of(text.begin(), text.end(), [](char c) { return c >= 0x20 && c < 0x7f; });
}

// Converting a finite double beyond float's range is undefined; it saturates to infinity here,
// which is what the wire would carry.
float to_float(double value) {
  constexpr double kMax = std::numeric_limits<float>::max();
  constexpr float kInfinity = std::numeric_limits<float>::infinity();
  if (std::isfinite(value) && std::abs(value) > kMax) return std::signbit(value) ? -kInfinity : kInfinity;
  return static_cast<float>(value);
}

}  // namespace

std::size_t encode_binary_response(std::span<std::uint8_t> out, Command command, ReturnCode status,
                                   std::span<const double> values, BinaryCrc crc) {
  if (!valid(command) || !is_return_code(static_cast<std::uint8_t>(status)) || values.size() > kAxisCount ||
      out.size() < kResponseBytes + crc_bytes(crc))
    return 0;
  out[0] = static_cast<std::uint8_t>(command);
  out[1] = kResponseDataBytes;
  out[2] = static_cast<std::uint8_t>(values.size());
  out[3] = static_cast<std::uint8_t>(status);
  for (std::size_t i = 0; i < kAxisCount; ++i)
    put_float_le(out.subspan(4 + i * kFloatBytes).first<kFloatBytes>(), i < values.size() ? to_float(values[i]) : 0.0f);
  return crc == BinaryCrc::crc16 ? append_crc(out, kResponseBytes) : kResponseBytes;
}

std::size_t encode_ascii_reply(std::span<std::uint8_t> out, Command command, std::span<const double> values) {
  if (!valid(command) || values.size() > kMaxValues) return 0;
  TextWriter w(out);
  w.put_upper(to_string(command));
  if (!values.empty()) {
    w.put('=');
    w.put_numbers(values);
  }
  w.put("\r\n");
  return w.written();
}

std::size_t encode_ascii_axis_reply(std::span<std::uint8_t> out, Command command, std::uint8_t axis, double value) {
  if (!valid(command) || axis >= kAxisCount) return 0;
  TextWriter w(out);
  w.put_upper(to_string(command));
  w.put_axis_assignment(axis, value);
  return w.written();
}

std::size_t encode_ascii_text_reply(std::span<std::uint8_t> out, Command command, std::string_view text) {
  if (!valid(command) || !printable(text)) return 0;
  TextWriter w(out);
  w.put_upper(to_string(command));
  w.put('=');
  w.put(text);
  w.put("\r\n");
  return w.written();
}

std::size_t encode_error_reply(std::span<std::uint8_t> out, ReturnCode code) {
  const auto number = static_cast<std::uint8_t>(code);
  if (code == ReturnCode::ok || !is_return_code(number)) return 0;
  TextWriter w(out);
  w.put('E');
  w.put_unsigned(number);
  w.put("\r\n");
  return w.written();
}

std::size_t encode_debug_line(std::span<std::uint8_t> out, std::string_view text) {
  if (!printable(text)) return 0;
  TextWriter w(out);
  w.put('@');
  w.put(text);
  w.put("\r\n");
  return w.written();
}

}  // namespace sdh::sdh2
