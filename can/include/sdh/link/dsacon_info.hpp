// SPDX-License-Identifier: Apache-2.0
#pragma once
// Reply payloads: the controller, sensor and matrix descriptions, the sensitivity and threshold
// readings, and the plain acknowledge. Every reply starts with a u16 error code. Decoders insist
// on the exact length (as the library does) and return nullopt otherwise; encoders are for the
// emulator and tests.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

namespace sdh::dsacon {

constexpr std::size_t kAcknowledgeBytes = 2;
/// The controller sends 18 bytes, one fewer than the 19 its fields add up to; the library insists
/// on 18. The missing byte is can_id's high byte: can_id decodes from one byte.
constexpr std::size_t kControllerInfoBytes = 18;
constexpr std::size_t kSensorInfoBytes = 12;
constexpr std::size_t kMatrixInfoBytes = 52;
constexpr std::size_t kSensitivityInfoBytes = 11;
constexpr std::size_t kThresholdInfoBytes = 4;

constexpr std::uint8_t kStatusOperable = 1u << 7;
constexpr std::uint8_t kStatusAcquisitionRunning = 1u << 6;
constexpr std::uint8_t kFeatureCanAvailable = 1u << 5;

/// The error code at the start of any reply, or nullopt when it is shorter than that.
std::optional<std::uint16_t> reply_error_code(std::span<const std::uint8_t> payload);

/// A plain acknowledge is exactly the error code.
std::optional<std::uint16_t> decode_acknowledge(std::span<const std::uint8_t> payload);
std::array<std::uint8_t, kAcknowledgeBytes> encode_acknowledge(std::uint16_t error_code);

struct ControllerInfo {
  std::uint16_t error_code = 0;
  std::uint32_t serial_no = 0;
  std::uint8_t hw_version = 0;
  std::uint16_t sw_version = 0;  ///< firmware release, e.g. 288
  std::uint8_t status_flags = 0;
  std::uint8_t feature_flags = 0;
  std::uint8_t senscon_type = 0;
  std::uint8_t active_interface = 0;
  std::uint32_t can_baudrate = 0;
  std::uint16_t can_id = 0;  ///< only its low byte travels (see kControllerInfoBytes)
};

std::optional<ControllerInfo> decode_controller_info(std::span<const std::uint8_t> payload);
/// can_id's high byte is not sent.
std::array<std::uint8_t, kControllerInfoBytes> encode_controller_info(const ControllerInfo& info);

struct SensorInfo {
  std::uint16_t error_code = 0;
  std::uint16_t nb_matrices = 0;
  std::uint16_t generated_by = 0;
  std::uint8_t hw_revision = 0;
  std::uint32_t serial_no = 0;
  std::uint8_t feature_flags = 0;
};

std::optional<SensorInfo> decode_sensor_info(std::span<const std::uint8_t> payload);
std::array<std::uint8_t, kSensorInfoBytes> encode_sensor_info(const SensorInfo& info);

struct MatrixInfo {
  std::uint16_t error_code = 0;
  float texel_width_mm = 0.0f;
  float texel_height_mm = 0.0f;
  std::uint16_t cells_x = 0;
  std::uint16_t cells_y = 0;
  std::array<std::uint8_t, 6> uid{};
  std::array<std::uint8_t, 2> reserved{};
  std::uint8_t hw_revision = 0;
  std::array<float, 3> center_mm{};  ///< matrix_center x, y, z
  std::array<float, 3> theta{};      ///< matrix_theta x, y, z; the library gives no unit
  /// A float32 in the library's packed struct, which is what makes 52 bytes (a u16 would make 50).
  float fullscale = 0.0f;
  std::uint8_t feature_flags = 0;
};

std::optional<MatrixInfo> decode_matrix_info(std::span<const std::uint8_t> payload);
std::array<std::uint8_t, kMatrixInfoBytes> encode_matrix_info(const MatrixInfo& info);

/// Reply to read sensitivity (0x12).
struct SensitivityInfo {
  std::uint16_t error_code = 0;
  std::uint8_t adjust_flags = 0;  ///< bit 1: the user may change the sensitivity
  float current = 0.0f;           ///< 0.0 least sensitive .. 1.0 most
  float factory = 0.0f;           ///< restored by a reset to factory
};

std::optional<SensitivityInfo> decode_sensitivity_info(std::span<const std::uint8_t> payload);
std::array<std::uint8_t, kSensitivityInfoBytes> encode_sensitivity_info(const SensitivityInfo& info);

/// Reply to read threshold (0x14).
struct ThresholdInfo {
  std::uint16_t error_code = 0;
  std::uint16_t threshold = 0;  ///< 0..4095
};

std::optional<ThresholdInfo> decode_threshold_info(std::span<const std::uint8_t> payload);
std::array<std::uint8_t, kThresholdInfoBytes> encode_threshold_info(const ThresholdInfo& info);

}  // namespace sdh::dsacon
