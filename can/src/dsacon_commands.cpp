// SPDX-License-Identifier: Apache-2.0
#include "sdh/link/dsacon_commands.hpp"

#include "sdh/link/dsacon_bytes.hpp"
#include "sdh/link/dsacon_packet.hpp"

namespace sdh::dsacon {
namespace {

constexpr std::uint16_t kMaxThreshold = 4095;

RequestPacket make_request(Command command, std::span<const std::uint8_t> payload = {}) {
  RequestPacket packet;
  packet.size = encode_packet(command_byte(command), payload, packet.bytes);
  return packet;
}

}  // namespace

RequestPacket request_controller_info() { return make_request(Command::controller_info); }
RequestPacket request_sensor_info() { return make_request(Command::sensor_info); }
RequestPacket request_controller_state() { return make_request(Command::controller_state); }
RequestPacket request_controller_features() { return make_request(Command::controller_features); }

RequestPacket request_matrix_info(std::uint8_t matrix) {
  const std::array<std::uint8_t, 1> payload{matrix};
  return make_request(Command::matrix_info, payload);
}

RequestPacket request_read_sensitivity(std::uint8_t matrix) {
  const std::array<std::uint8_t, 1> payload{matrix};
  return make_request(Command::read_sensitivity, payload);
}

RequestPacket request_read_threshold(std::uint8_t matrix) {
  const std::array<std::uint8_t, 1> payload{matrix};
  return make_request(Command::read_threshold, payload);
}

RequestPacket request_configure_acquisition(const AcquisitionConfig& config) {
  std::array<std::uint8_t, 3> payload{};
  payload[0] =
      static_cast<std::uint8_t>((config.acquire ? kAcquireOn : 0) | (config.single_shot ? kAcquireSingleShot : 0) |
                                (config.rle ? kAcquireRle : 0));
  put_u16(payload, 1, config.rate);
  return make_request(Command::configure_acquisition, payload);
}

RequestPacket request_stop_acquisition() {
  return request_configure_acquisition(AcquisitionConfig{false, false, true, 0});
}

std::uint8_t setting_flags_byte(const SettingFlags& flags) {
  return static_cast<std::uint8_t>((flags.persistent ? kSettingPersistent : 0) |
                                   (flags.all_matrices ? kSettingAllMatrices : 0) |
                                   (flags.reset_to_factory ? kSettingResetToFactory : 0));
}

SettingFlags decode_setting_flags(std::uint8_t byte) {
  return SettingFlags{(byte & kSettingPersistent) != 0, (byte & kSettingAllMatrices) != 0,
                      (byte & kSettingResetToFactory) != 0};
}

std::optional<RequestPacket> request_set_sensitivity(const SensitivityRequest& request) {
  // Written so that NaN fails too.
  if (!(request.sensitivity >= 0.0f && request.sensitivity <= 1.0f)) return std::nullopt;
  std::array<std::uint8_t, 6> payload{};
  payload[0] = setting_flags_byte(request.flags);
  payload[1] = request.matrix;
  put_f32(payload, 2, request.sensitivity);
  return make_request(Command::set_sensitivity, payload);
}

std::optional<RequestPacket> request_set_threshold(const ThresholdRequest& request) {
  if (request.threshold > kMaxThreshold) return std::nullopt;
  std::array<std::uint8_t, 4> payload{};
  payload[0] = setting_flags_byte(request.flags);
  payload[1] = request.matrix;
  put_u16(payload, 2, request.threshold);
  return make_request(Command::set_threshold, payload);
}

std::optional<AcquisitionConfig> decode_configure_acquisition(std::span<const std::uint8_t> payload) {
  if (payload.size() != 3) return std::nullopt;
  const std::uint8_t flags = payload[0];
  return AcquisitionConfig{(flags & kAcquireOn) != 0, (flags & kAcquireSingleShot) != 0, (flags & kAcquireRle) != 0,
                           get_u16(payload, 1)};
}

std::optional<std::uint8_t> decode_matrix_number(std::span<const std::uint8_t> payload) {
  if (payload.size() != 1) return std::nullopt;
  return payload[0];
}

std::optional<SensitivityRequest> decode_set_sensitivity(std::span<const std::uint8_t> payload) {
  if (payload.size() != 6) return std::nullopt;
  return SensitivityRequest{decode_setting_flags(payload[0]), payload[1], get_f32(payload, 2)};
}

std::optional<ThresholdRequest> decode_set_threshold(std::span<const std::uint8_t> payload) {
  if (payload.size() != 4) return std::nullopt;
  return ThresholdRequest{decode_setting_flags(payload[0]), payload[1], get_u16(payload, 2)};
}

}  // namespace sdh::dsacon
