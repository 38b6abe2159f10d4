// SPDX-License-Identifier: Apache-2.0
#include "sdh/link/sdh2_binary.hpp"

#include "sdh/link/sdh2_crc.hpp"

#include <bit>

namespace sdh::sdh2 {

void put_float_le(std::span<std::uint8_t, kFloatBytes> out, float value) {
  const auto bits = std::bit_cast<std::uint32_t>(value);
  for (std::size_t i = 0; i < kFloatBytes; ++i) out[i] = static_cast<std::uint8_t>(bits >> (8 * i));
}

float get_float_le(std::span<const std::uint8_t, kFloatBytes> bytes) {
  std::uint32_t bits = 0;
  for (std::size_t i = 0; i < kFloatBytes; ++i) bits |= std::uint32_t{bytes[i]} << (8 * i);
  return std::bit_cast<float>(bits);
}

std::size_t append_crc(std::span<std::uint8_t> out, std::size_t length) {
  if (length < 3 || length > out.size() || out.size() - length < kCrcBytes || out[1] > 255 - kCrcBytes) return 0;
  out[1] = static_cast<std::uint8_t>(out[1] + kCrcBytes);
  const std::uint16_t crc = crc16(out.first(length));
  out[length] = static_cast<std::uint8_t>(crc & 0xFF);
  out[length + 1] = static_cast<std::uint8_t>(crc >> 8);
  return length + kCrcBytes;
}

std::uint16_t carried_crc(std::span<const std::uint8_t> message) {
  if (message.size() < kCrcBytes) return 0;
  const std::size_t at = message.size() - kCrcBytes;
  return static_cast<std::uint16_t>(message[at] | (message[at + 1] << 8));
}

bool crc_matches(std::span<const std::uint8_t> message) {
  if (message.size() < kCrcBytes) return false;
  return crc16(message.first(message.size() - kCrcBytes)) == carried_crc(message);
}

HeaderCheck check_header(Direction direction, std::span<const std::uint8_t> prefix, BinaryCrc crc) {
  using Verdict = HeaderCheck::Verdict;
  const bool response = direction == Direction::to_host;
  // nb_data_bytes covers nb_valid_parameters (and a response's status) before the floats, and
  // the CRC after them.
  const std::size_t fixed_data_bytes = (response ? 2u : 1u) + crc_bytes(crc);

  if (prefix.empty()) return {};
  if (!is_command_code(prefix[0])) return {Verdict::invalid, 0};
  if (prefix.size() < 2) return {};
  const std::size_t data_bytes = prefix[1];
  if (data_bytes < fixed_data_bytes || (data_bytes - fixed_data_bytes) % kFloatBytes != 0 ||
      (data_bytes - fixed_data_bytes) / kFloatBytes > kAxisCount)
    return {Verdict::invalid, 0};
  if (prefix.size() < 3) return {};
  if (prefix[2] > (data_bytes - fixed_data_bytes) / kFloatBytes) return {Verdict::invalid, 0};
  if (response) {
    if (prefix.size() < 4) return {};
    if (!is_return_code(prefix[3])) return {Verdict::invalid, 0};
  }
  return {Verdict::complete, 2u + data_bytes};
}

}  // namespace sdh::sdh2
