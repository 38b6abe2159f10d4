// SPDX-License-Identifier: Apache-2.0
#include "sdh/link/dsacon_codes.hpp"

#include <array>

namespace sdh::dsacon {
namespace {

constexpr std::array<const char*, 28> kErrorNames{
    "E_SUCCESS",
    "E_NOT_AVAILABLE",
    "E_NO_SENSOR",
    "E_NOT_INITIALIZED",
    "E_ALREADY_RUNNING",
    "E_FEATURE_NOT_SUPPORTED",
    "E_INCONSISTENT_DATA",
    "E_TIMEOUT",
    "E_READ_ERROR",
    "E_WRITE_ERROR",
    "E_INSUFFICIENT_RESOURCES",
    "E_CHECKSUM_ERROR",
    "E_CMD_NOT_ENOUGH_PARAMS",
    "E_CMD_UNKNOWN",
    "E_CMD_FORMAT_ERROR",
    "E_ACCESS_DENIED",
    "E_ALREADY_OPEN",
    "E_CMD_FAILED",
    "E_CMD_ABORTED",
    "E_INVALID_HANDLE",
    "E_DEVICE_NOT_FOUND",
    "E_DEVICE_NOT_OPENED",
    "E_IO_ERROR",
    "E_INVALID_PARAMETER",
    "E_INDEX_OUT_OF_BOUNDS",
    "E_CMD_PENDING",
    "E_OVERRUN",
    "E_RANGE_ERROR",
};
static_assert(kErrorNames.size() == error_code_value(ErrorCode::range_error) + 1u);

}  // namespace

const char* command_name(std::uint8_t command) {
  switch (static_cast<Command>(command)) {
    case Command::full_frame: return "full_frame";
    case Command::controller_info: return "controller_info";
    case Command::sensor_info: return "sensor_info";
    case Command::configure_acquisition: return "configure_acquisition";
    case Command::read_matrix_mask: return "read_matrix_mask";
    case Command::read_descriptor_string: return "read_descriptor_string";
    case Command::loop: return "loop";
    case Command::controller_state: return "controller_state";
    case Command::matrix_info: return "matrix_info";
    case Command::set_sample_rate: return "set_sample_rate";
    case Command::set_control_vector: return "set_control_vector";
    case Command::get_control_vector: return "get_control_vector";
    case Command::set_sensitivity: return "set_sensitivity";
    case Command::controller_features: return "controller_features";
    case Command::read_sensitivity: return "read_sensitivity";
    case Command::set_threshold: return "set_threshold";
    case Command::read_threshold: return "read_threshold";
    case Command::set_dynamic_mask: return "set_dynamic_mask";
  }
  return "unknown";
}

const char* error_code_name(std::uint16_t code) {
  return code < kErrorNames.size() ? kErrorNames[code] : "unknown error code";
}

}  // namespace sdh::dsacon
