// SPDX-License-Identifier: Apache-2.0
#include "sdh/link/sdh2_commands.hpp"

#include <array>

namespace sdh::sdh2 {

namespace {

// Indexed by code − kFirstCommandCode, in the firmware's order.
constexpr std::array<const char*, kLastCommandCode - kFirstCommandCode + 1> kCommandNames{
    "v",
    "vel",
    "rvel",
    "pos",
    "state",
    "p",
    "a",
    "m",
    "stop",
    "vp",
    "con",
    "tpap",
    "tvav",
    "vlim",
    "alim",
    "pos_save",
    "ref",
    "temp",
    "id",
    "sn",
    "ver",
    "ver_date",
    "soc",
    "soc_date",
    "numaxis",
    "p_min",
    "p_max",
    "p_offset",
    "get_duration",
    "igrip",
    "ihold",
    "selgrip",
    "grip",
    "pid",
    "kv",
    "ilim",
    "power",
    "demo",
    "user_errors",
    "terminal",
    "debug",
    "use_fixed_length",
    "change_rs232",
    "change_channel",
};

constexpr std::array<const char*, kReturnCodeCount> kReturnCodeNames{
    "ok",
    "not_available",
    "not_initialized",
    "already_running",
    "feature_not_supported",
    "inconsistent_data",
    "timeout",
    "read_error",
    "write_error",
    "insufficient_resources",
    "checksum_error",
    "not_enough_params",
    "no_params_expected",
    "cmd_unknown",
    "cmd_format_error",
    "access_denied",
    "already_open",
    "cmd_failed",
    "cmd_aborted",
    "invalid_handle",
    "device_not_found",
    "device_not_opened",
    "io_error",
    "invalid_parameter",
    "range_error",
    "no_datapipe",
    "index_out_of_bounds",
    "homing_error",
    "axis_disabled",
    "over_temperature",
    "max_commands_exceeded",
    "invalid_password",
    "max_commandline_exceeded",
    "crc_error",
    "no_command",
    "internal",
    "unknown_error",
};

char lower(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }

}  // namespace

bool is_command_code(std::uint8_t code) { return code >= kFirstCommandCode && code <= kLastCommandCode; }

bool is_return_code(std::uint8_t code) { return code < kReturnCodeCount; }

bool has_binary_form(Command command) {
  switch (command) {
    case Command::v:
    case Command::vel:
    case Command::rvel:
    case Command::pos:
    case Command::state:
    case Command::p:
    case Command::a:
    case Command::tpap:
    case Command::tvav:
    case Command::ilim:
    case Command::power: return true;
    default: return false;
  }
}

bool has_text_reply(Command command) {
  switch (command) {
    case Command::ver:
    case Command::ver_date:
    case Command::soc:
    case Command::soc_date:
    case Command::id:
    case Command::sn: return true;
    default: return false;
  }
}

std::optional<Command> command_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kCommandNames.size(); ++i) {
    const std::string_view candidate = kCommandNames[i];
    if (candidate.size() != name.size()) continue;
    bool same = true;
    for (std::size_t k = 0; k < name.size() && same; ++k) same = lower(name[k]) == candidate[k];
    if (same) return static_cast<Command>(kFirstCommandCode + i);
  }
  return std::nullopt;
}

const char* to_string(Command command) {
  const auto code = static_cast<std::uint8_t>(command);
  return is_command_code(code) ? kCommandNames[code - kFirstCommandCode] : "unknown";
}

const char* to_string(ReturnCode code) {
  const auto n = static_cast<std::uint8_t>(code);
  return is_return_code(n) ? kReturnCodeNames[n] : "unknown";
}

const char* to_string(AxisState state) {
  switch (state) {
    case AxisState::idle: return "idle";
    case AxisState::positioning: return "positioning";
    case AxisState::speed_mode: return "speed_mode";
    case AxisState::not_initialized: return "not_initialized";
    case AxisState::cw_blocked: return "cw_blocked";
    case AxisState::ccw_blocked: return "ccw_blocked";
    case AxisState::disabled: return "disabled";
    case AxisState::limits_reached: return "limits_reached";
  }
  return "unknown";
}

}  // namespace sdh::sdh2
