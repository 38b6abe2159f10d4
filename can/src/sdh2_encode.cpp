// SPDX-License-Identifier: Apache-2.0
#include "sdh/link/sdh2_encode.hpp"

#include "sdh/link/sdh2_binary.hpp"
#include "sdh/link/sdh2_text.hpp"

#include <cmath>
#include <limits>

namespace sdh::sdh2 {

namespace {

bool valid(Command command) { return is_command_code(static_cast<std::uint8_t>(command)); }

// A double beyond float's range would arrive as infinity, so it is refused like one.
bool fits_float(double value) {
  return std::isfinite(value) && std::abs(value) <= double{std::numeric_limits<float>::max()};
}

}  // namespace

std::size_t encode_binary_read(std::span<std::uint8_t> out, Command command, BinaryCrc crc) {
  if (!valid(command) || out.size() < kReadRequestBytes + crc_bytes(crc)) return 0;
  out[0] = static_cast<std::uint8_t>(command);
  out[1] = kReadRequestDataBytes;
  out[2] = 0;
  return crc == BinaryCrc::crc16 ? append_crc(out, kReadRequestBytes) : kReadRequestBytes;
}

std::size_t encode_binary_write(std::span<std::uint8_t> out, Command command,
                                std::span<const double, kAxisCount> values, BinaryCrc crc) {
  if (!valid(command) || out.size() < kWriteRequestBytes + crc_bytes(crc)) return 0;
  for (const double value : values)
    if (!fits_float(value)) return 0;
  out[0] = static_cast<std::uint8_t>(command);
  out[1] = kWriteRequestDataBytes;
  out[2] = static_cast<std::uint8_t>(kAxisCount);
  for (std::size_t i = 0; i < kAxisCount; ++i)
    put_float_le(out.subspan(3 + i * kFloatBytes).first<kFloatBytes>(), static_cast<float>(values[i]));
  return crc == BinaryCrc::crc16 ? append_crc(out, kWriteRequestBytes) : kWriteRequestBytes;
}

std::size_t encode_ascii_read(std::span<std::uint8_t> out, Command command) {
  if (!valid(command)) return 0;
  TextWriter w(out);
  w.put(to_string(command));
  w.put("\r\n");
  return w.written();
}

std::size_t encode_ascii_write(std::span<std::uint8_t> out, Command command, std::span<const double> values) {
  if (!valid(command) || values.empty() || values.size() > kMaxValues) return 0;
  TextWriter w(out);
  w.put(to_string(command));
  w.put('=');
  w.put_numbers(values);
  w.put("\r\n");
  return w.written();
}

std::size_t encode_ascii_axis_read(std::span<std::uint8_t> out, Command command, std::uint8_t axis) {
  if (!valid(command) || axis >= kAxisCount) return 0;
  TextWriter w(out);
  w.put(to_string(command));
  w.put('(');
  w.put_unsigned(axis);
  w.put(")\r\n");
  return w.written();
}

std::size_t encode_ascii_axis_write(std::span<std::uint8_t> out, Command command, std::uint8_t axis, double value) {
  if (!valid(command) || axis >= kAxisCount) return 0;
  TextWriter w(out);
  w.put(to_string(command));
  w.put_axis_assignment(axis, value);
  return w.written();
}

std::size_t encode_resync(std::span<std::uint8_t> out) {
  TextWriter w(out);
  w.put(" \r\n");
  return w.written();
}

}  // namespace sdh::sdh2
