// SPDX-License-Identifier: Apache-2.0
#pragma once
// Requests from the host, as whole packets ready to send, and their payload decoders (for the
// emulator). Layouts as Schunk's library sends them (sdh/dsa.cpp).

#include "sdh/link/dsacon_codes.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

namespace sdh::dsacon {

/// One encoded request packet; the longest (set sensitivity) is 14 bytes.
struct RequestPacket {
  std::array<std::uint8_t, 16> bytes{};
  std::size_t size = 0;
  std::span<const std::uint8_t> view() const { return std::span<const std::uint8_t>(bytes).first(size); }
};

constexpr std::uint8_t kAcquireOn = 1u << 7;
constexpr std::uint8_t kAcquireSingleShot = 1u << 6;
constexpr std::uint8_t kAcquireRle = 1u << 0;

/// The rate the controller pushes frames at when asked for any rate above 0.
constexpr double kPushFramesPerSecond = 30.0;

/// Configure acquisition (0x03), payload [flags, rate u16 LE]. The library never sets single
/// shot: it asks for one frame with acquisition on and rate 0, and stops pushing with
/// acquisition off and rate 0. Any rate above 0 pushes at the controller's highest (30 fps).
struct AcquisitionConfig {
  bool acquire = false;
  bool single_shot = false;
  bool rle = false;
  std::uint16_t rate = 0;
};

constexpr std::uint8_t kSettingPersistent = 1u << 7;
constexpr std::uint8_t kSettingAllMatrices = 1u << 1;
constexpr std::uint8_t kSettingResetToFactory = 1u << 0;

/// The flags byte of set sensitivity and set threshold. The firmware does not answer a persistent
/// write (the library does not wait for one); persistent writes wear the configuration memory
/// (about 100,000 cycles).
struct SettingFlags {
  bool persistent = false;
  bool all_matrices = false;
  bool reset_to_factory = false;
};

/// Set sensitivity (0x0F), payload [flags, matrix, float32 LE].
struct SensitivityRequest {
  SettingFlags flags{};
  std::uint8_t matrix = 0;
  float sensitivity = 0.0f;  ///< 0.0 least .. 1.0 most sensitive; factory 0.5
};

/// Set threshold (0x13), payload [flags, matrix, u16 LE].
struct ThresholdRequest {
  SettingFlags flags{};
  std::uint8_t matrix = 0;
  std::uint16_t threshold = 0;  ///< 0..4095
};

RequestPacket request_controller_info();
RequestPacket request_sensor_info();
/// Matrix info (0x0B), payload [matrix number].
RequestPacket request_matrix_info(std::uint8_t matrix);
RequestPacket request_configure_acquisition(const AcquisitionConfig& config);
/// What the library sends to stop push mode: acquisition off, RLE on, rate 0.
RequestPacket request_stop_acquisition();
/// Controller state (0x0A) and controller features (0x10): the library names both queries but never
/// sends them, so their payload is not known; these send none. The reply layouts are unknown too.
RequestPacket request_controller_state();
RequestPacket request_controller_features();
/// nullopt unless 0.0 <= sensitivity <= 1.0.
std::optional<RequestPacket> request_set_sensitivity(const SensitivityRequest& request);
/// Read sensitivity (0x12), payload [matrix number].
RequestPacket request_read_sensitivity(std::uint8_t matrix);
/// nullopt when the threshold exceeds 4095.
std::optional<RequestPacket> request_set_threshold(const ThresholdRequest& request);
/// Read threshold (0x14), payload [matrix number].
RequestPacket request_read_threshold(std::uint8_t matrix);

std::uint8_t setting_flags_byte(const SettingFlags& flags);
SettingFlags decode_setting_flags(std::uint8_t byte);

/// Payload decoders for the controller's side; nullopt when the length is not exact.
std::optional<AcquisitionConfig> decode_configure_acquisition(std::span<const std::uint8_t> payload);
/// The matrix number of matrix info, read sensitivity and read threshold.
std::optional<std::uint8_t> decode_matrix_number(std::span<const std::uint8_t> payload);
std::optional<SensitivityRequest> decode_set_sensitivity(std::span<const std::uint8_t> payload);
std::optional<ThresholdRequest> decode_set_threshold(std::span<const std::uint8_t> payload);

}  // namespace sdh::dsacon
