// SPDX-License-Identifier: Apache-2.0
#include "sdh/link/dsacon_info.hpp"

#include "sdh/link/dsacon_bytes.hpp"

#include <algorithm>

namespace sdh::dsacon {

std::optional<std::uint16_t> reply_error_code(std::span<const std::uint8_t> payload) {
  if (payload.size() < 2) return std::nullopt;
  return get_u16(payload, 0);
}

std::optional<std::uint16_t> decode_acknowledge(std::span<const std::uint8_t> payload) {
  if (payload.size() != kAcknowledgeBytes) return std::nullopt;
  return get_u16(payload, 0);
}

std::array<std::uint8_t, kAcknowledgeBytes> encode_acknowledge(std::uint16_t error_code) {
  std::array<std::uint8_t, kAcknowledgeBytes> bytes{};
  put_u16(bytes, 0, error_code);
  return bytes;
}

std::optional<ControllerInfo> decode_controller_info(std::span<const std::uint8_t> p) {
  if (p.size() != kControllerInfoBytes) return std::nullopt;
  ControllerInfo info;
  info.error_code = get_u16(p, 0);
  info.serial_no = get_u32(p, 2);
  info.hw_version = p[6];
  info.sw_version = get_u16(p, 7);
  info.status_flags = p[9];
  info.feature_flags = p[10];
  info.senscon_type = p[11];
  info.active_interface = p[12];
  info.can_baudrate = get_u32(p, 13);
  info.can_id = p[17];
  return info;
}

std::array<std::uint8_t, kControllerInfoBytes> encode_controller_info(const ControllerInfo& info) {
  std::array<std::uint8_t, kControllerInfoBytes> bytes{};
  put_u16(bytes, 0, info.error_code);
  put_u32(bytes, 2, info.serial_no);
  bytes[6] = info.hw_version;
  put_u16(bytes, 7, info.sw_version);
  bytes[9] = info.status_flags;
  bytes[10] = info.feature_flags;
  bytes[11] = info.senscon_type;
  bytes[12] = info.active_interface;
  put_u32(bytes, 13, info.can_baudrate);
  bytes[17] = static_cast<std::uint8_t>(info.can_id & 0xFF);
  return bytes;
}

std::optional<SensorInfo> decode_sensor_info(std::span<const std::uint8_t> p) {
  if (p.size() != kSensorInfoBytes) return std::nullopt;
  SensorInfo info;
  info.error_code = get_u16(p, 0);
  info.nb_matrices = get_u16(p, 2);
  info.generated_by = get_u16(p, 4);
  info.hw_revision = p[6];
  info.serial_no = get_u32(p, 7);
  info.feature_flags = p[11];
  return info;
}

std::array<std::uint8_t, kSensorInfoBytes> encode_sensor_info(const SensorInfo& info) {
  std::array<std::uint8_t, kSensorInfoBytes> bytes{};
  put_u16(bytes, 0, info.error_code);
  put_u16(bytes, 2, info.nb_matrices);
  put_u16(bytes, 4, info.generated_by);
  bytes[6] = info.hw_revision;
  put_u32(bytes, 7, info.serial_no);
  bytes[11] = info.feature_flags;
  return bytes;
}

namespace {
// Byte offsets of the matrix info's fields.
constexpr std::size_t kMatrixTexelWidthAt = 2;
constexpr std::size_t kMatrixTexelHeightAt = 6;
constexpr std::size_t kMatrixCellsXAt = 10;
constexpr std::size_t kMatrixCellsYAt = 12;
constexpr std::size_t kMatrixUidAt = 14;
constexpr std::size_t kMatrixReservedAt = 20;
constexpr std::size_t kMatrixHwRevisionAt = 22;
constexpr std::size_t kMatrixCenterAt = 23;
constexpr std::size_t kMatrixThetaAt = 35;
constexpr std::size_t kMatrixFullscaleAt = 47;
constexpr std::size_t kMatrixFeatureFlagsAt = 51;
static_assert(kMatrixFeatureFlagsAt + 1 == kMatrixInfoBytes);
}  // namespace

std::optional<MatrixInfo> decode_matrix_info(std::span<const std::uint8_t> p) {
  if (p.size() != kMatrixInfoBytes) return std::nullopt;
  MatrixInfo info;
  info.error_code = get_u16(p, 0);
  info.texel_width_mm = get_f32(p, kMatrixTexelWidthAt);
  info.texel_height_mm = get_f32(p, kMatrixTexelHeightAt);
  info.cells_x = get_u16(p, kMatrixCellsXAt);
  info.cells_y = get_u16(p, kMatrixCellsYAt);
  std::copy_n(p.begin() + kMatrixUidAt, info.uid.size(), info.uid.begin());
  std::copy_n(p.begin() + kMatrixReservedAt, info.reserved.size(), info.reserved.begin());
  info.hw_revision = p[kMatrixHwRevisionAt];
  for (std::size_t i = 0; i < 3; ++i) {
    info.center_mm[i] = get_f32(p, kMatrixCenterAt + 4 * i);
    info.theta[i] = get_f32(p, kMatrixThetaAt + 4 * i);
  }
  info.fullscale = get_f32(p, kMatrixFullscaleAt);
  info.feature_flags = p[kMatrixFeatureFlagsAt];
  return info;
}

std::array<std::uint8_t, kMatrixInfoBytes> encode_matrix_info(const MatrixInfo& info) {
  std::array<std::uint8_t, kMatrixInfoBytes> bytes{};
  put_u16(bytes, 0, info.error_code);
  put_f32(bytes, kMatrixTexelWidthAt, info.texel_width_mm);
  put_f32(bytes, kMatrixTexelHeightAt, info.texel_height_mm);
  put_u16(bytes, kMatrixCellsXAt, info.cells_x);
  put_u16(bytes, kMatrixCellsYAt, info.cells_y);
  std::copy(info.uid.begin(), info.uid.end(), bytes.begin() + kMatrixUidAt);
  std::copy(info.reserved.begin(), info.reserved.end(), bytes.begin() + kMatrixReservedAt);
  bytes[kMatrixHwRevisionAt] = info.hw_revision;
  for (std::size_t i = 0; i < 3; ++i) {
    put_f32(bytes, kMatrixCenterAt + 4 * i, info.center_mm[i]);
    put_f32(bytes, kMatrixThetaAt + 4 * i, info.theta[i]);
  }
  put_f32(bytes, kMatrixFullscaleAt, info.fullscale);
  bytes[kMatrixFeatureFlagsAt] = info.feature_flags;
  return bytes;
}

std::optional<SensitivityInfo> decode_sensitivity_info(std::span<const std::uint8_t> p) {
  if (p.size() != kSensitivityInfoBytes) return std::nullopt;
  SensitivityInfo info;
  info.error_code = get_u16(p, 0);
  info.adjust_flags = p[2];
  info.current = get_f32(p, 3);
  info.factory = get_f32(p, 7);
  return info;
}

std::array<std::uint8_t, kSensitivityInfoBytes> encode_sensitivity_info(const SensitivityInfo& info) {
  std::array<std::uint8_t, kSensitivityInfoBytes> bytes{};
  put_u16(bytes, 0, info.error_code);
  bytes[2] = info.adjust_flags;
  put_f32(bytes, 3, info.current);
  put_f32(bytes, 7, info.factory);
  return bytes;
}

std::optional<ThresholdInfo> decode_threshold_info(std::span<const std::uint8_t> p) {
  if (p.size() != kThresholdInfoBytes) return std::nullopt;
  return ThresholdInfo{get_u16(p, 0), get_u16(p, 2)};
}

std::array<std::uint8_t, kThresholdInfoBytes> encode_threshold_info(const ThresholdInfo& info) {
  std::array<std::uint8_t, kThresholdInfoBytes> bytes{};
  put_u16(bytes, 0, info.error_code);
  put_u16(bytes, 2, info.threshold);
  return bytes;
}

}  // namespace sdh::dsacon
