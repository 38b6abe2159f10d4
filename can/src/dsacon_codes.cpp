#include "sdh/link/dsacon_codes.hpp"

#include <array>

namespace sdh::dsacon {
namespace {

constexpr std::array<const char*, 28> kErrorNames{
    "E_SUCCESS",           "E_NOT_AVAILABLE",         "E_NO_SENSOR",           "E_NOT_INITIALIZED",
    "E_ALREADY_RUNNING",   "E_FEATURE_NOT_SUPPORTED", "E_INCONSISTENT_DATA",   "E_TIMEOUT",
    "E_READ_ERROR",        "E_WRITE_ERROR",           "E_INSUFFICIENT_RESOURCES", "E_CHECKSUM_ERROR",
    "E_CMD_NOT_ENOUGH_PARAMS", "E_CMD_UNKNOWN",       "E_CMD_FORMAT_ERROR",    "E_ACCESS_DENIED",
    "E_ALREADY_OPEN",      "E_CMD_FAILED",            "E_CMD_ABORTED",         "E_INVALID_HANDLE",
    "E_DEVICE_NOT_FOUND",  "E_DEVICE_NOT_OPENED",     "E_IO_ERROR",            "E_INVALID_PARAMETER",
    "E_INDEX_OUT_OF_BOUNDS", "E_CMD_PENDING",         "E_OVERRUN",             "E_RANGE_ERROR",
};
static_assert(kErrorNames.size() == error_code_value(ErrorCode::range_error) + 1u);

}  // namespace

const char* error_code_name(std::uint16_t code) {
  return code < kErrorNames.size() ? kErrorNames[code] : "unknown error code";
}

}  // namespace sdh::dsacon
