#include "sdh/link/sdh2_binary.hpp"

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

HeaderCheck check_header(Direction direction, std::span<const std::uint8_t> prefix) {
  using Verdict = HeaderCheck::Verdict;
  const bool response = direction == Direction::to_host;
  // nb_data_bytes covers nb_valid_parameters (and a response's status) before the floats.
  const std::uint8_t fixed_data_bytes = response ? 2 : 1;

  if (prefix.empty()) return {};
  if (!is_command_code(prefix[0])) return {Verdict::invalid, 0};
  if (prefix.size() < 2) return {};
  const std::uint8_t data_bytes = prefix[1];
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
