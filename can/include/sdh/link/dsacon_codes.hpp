// SPDX-License-Identifier: Apache-2.0
#pragma once
// The DSACON32m's command ids and error codes, as Schunk's SDHLibrary-CPP (sdh/dsa.cpp, dsa.h)
// names them after Weiss Robotics' "DSACON32 Command Set Reference Manual".

#include <cstdint>

namespace sdh::dsacon {

/// A packet's command byte. Replies carry the id of the request they answer; pushed frames
/// are `full_frame`.
enum class Command : std::uint8_t {
  full_frame = 0x00,
  controller_info = 0x01,
  sensor_info = 0x02,
  configure_acquisition = 0x03,
  read_matrix_mask = 0x04,
  read_descriptor_string = 0x05,
  loop = 0x06,
  controller_state = 0x0A,
  matrix_info = 0x0B,
  set_sample_rate = 0x0C,
  set_control_vector = 0x0D,
  get_control_vector = 0x0E,
  set_sensitivity = 0x0F,
  controller_features = 0x10,
  read_sensitivity = 0x12,
  set_threshold = 0x13,
  read_threshold = 0x14,
  set_dynamic_mask = 0xAB,
};

constexpr std::uint8_t command_byte(Command command) { return static_cast<std::uint8_t>(command); }

/// The command's name as the library's enum spells it in lower case, or "unknown".
const char* command_name(std::uint8_t command);

/// The u16 error code that starts every reply; its numeric values are the order of the
/// library's enum.
enum class ErrorCode : std::uint16_t {
  success = 0,
  not_available = 1,
  no_sensor = 2,
  not_initialized = 3,
  already_running = 4,
  feature_not_supported = 5,
  inconsistent_data = 6,
  timeout = 7,
  read_error = 8,
  write_error = 9,
  insufficient_resources = 10,
  checksum_error = 11,
  cmd_not_enough_params = 12,
  cmd_unknown = 13,
  cmd_format_error = 14,
  access_denied = 15,
  already_open = 16,
  cmd_failed = 17,
  cmd_aborted = 18,
  invalid_handle = 19,
  device_not_found = 20,
  device_not_opened = 21,
  io_error = 22,
  invalid_parameter = 23,
  index_out_of_bounds = 24,
  cmd_pending = 25,  ///< the request is being processed: another reply follows
  overrun = 26,
  range_error = 27,
};

constexpr std::uint16_t error_code_value(ErrorCode code) { return static_cast<std::uint16_t>(code); }

/// The library's name of an error code ("E_SUCCESS", "E_CMD_PENDING", ...), or
/// "unknown error code" for values past the list.
const char* error_code_name(std::uint16_t code);

}  // namespace sdh::dsacon
