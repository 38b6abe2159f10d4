// SPDX-License-Identifier: Apache-2.0
#pragma once
// The SDH2 joint controller's vocabulary: its commands with their binary codes and ASCII names,
// its return / error codes, and the few enumerations its values stand for. Numbers are the
// firmware's (Schunk's sdh_command_codes.h, sdh_return_codes.h, sdhbase.h): never renumber.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace sdh::sdh2 {

/// Axes of the hand: 0 base rotation, 1/2 finger 0, 3/4 finger 1 (thumb), 5/6 finger 2.
constexpr std::size_t kAxisCount = 7;
/// The most values one ASCII reply carries: `temp` gives 7 axes, the controller and the PCB.
constexpr std::size_t kMaxValues = 9;
/// Axis value meaning "all axes" (a command without `(axis)`).
constexpr std::int8_t kAllAxes = -1;

/// A command, valued by its binary code. Every command has an ASCII name (`to_string`), but the
/// firmware implements only some in binary (`has_binary_form`).
enum class Command : std::uint8_t {
  // Movement
  v = 128,      ///< target velocities, °/s
  vel = 129,    ///< actual velocities, °/s
  rvel = 130,   ///< reference velocities of the ramp controller, °/s
  pos = 131,    ///< actual angles, °
  state = 132,  ///< axis states (AxisState)
  p = 133,      ///< target angles, °
  a = 134,      ///< target accelerations, °/s²
  m = 135,      ///< start the coordinated move; the reply is its duration in s
  stop = 136,   ///< stop all axes
  vp = 137,     ///< velocity profile (VelocityProfile)
  con = 138,    ///< controller type (Controller)
  tpap = 139,   ///< set target angles, get actual angles
  tvav = 140,   ///< set target velocities, get actual velocities
  // Diagnostics and identification
  vlim = 141,  ///< velocity limits, °/s
  alim = 142,  ///< acceleration limits, °/s²
  pos_save = 143,
  ref = 144,   ///< reference (home) axes
  temp = 145,  ///< temperatures, °C: 7 axes, controller, PCB
  id = 146,
  sn = 147,   ///< serial number
  ver = 148,  ///< firmware version, e.g. "0.0.3.1"
  ver_date = 149,
  soc = 150,
  soc_date = 151,
  numaxis = 152,
  p_min = 153,  ///< lower angle limits, °
  p_max = 154,  ///< upper angle limits, °
  p_offset = 155,
  get_duration = 156,
  // Grasps
  igrip = 157,  ///< motor currents while gripping, A
  ihold = 158,  ///< motor currents while holding, A
  selgrip = 159,
  grip = 160,
  // Setup and configuration
  pid = 161,
  kv = 162,
  ilim = 163,   ///< motor current limits, A
  power = 164,  ///< axis power on (1) / off (0)
  // Miscellaneous
  demo = 165,
  user_errors = 166,
  terminal = 167,
  debug = 168,
  use_fixed_length = 169,
  change_rs232 = 170,
  change_channel = 171,
};

constexpr std::uint8_t kFirstCommandCode = 128;
constexpr std::uint8_t kLastCommandCode = 171;

/// How a request travels. ASCII and binary messages share the stream.
enum class Encoding : std::uint8_t { ascii, binary };

/// The firmware's return codes: the status byte of a binary response and the n of an `E<n>`
/// reply (the same enumeration, DSA_STAT, in the firmware).
enum class ReturnCode : std::uint8_t {
  ok = 0,
  not_available = 1,
  not_initialized = 2,
  already_running = 3,
  feature_not_supported = 4,
  inconsistent_data = 5,
  timeout = 6,
  read_error = 7,
  write_error = 8,
  insufficient_resources = 9,
  checksum_error = 10,
  not_enough_params = 11,
  no_params_expected = 12,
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
  range_error = 24,
  no_datapipe = 25,
  index_out_of_bounds = 26,
  homing_error = 27,
  axis_disabled = 28,
  over_temperature = 29,
  max_commands_exceeded = 30,
  invalid_password = 31,
  max_commandline_exceeded = 32,
  crc_error = 33,
  no_command = 34,
  internal = 35,
  unknown_error = 36,
};

/// Return codes are below this; a larger status byte or E<n> did not come from the firmware.
constexpr std::uint8_t kReturnCodeCount = 37;

/// What `state` reports per axis.
enum class AxisState : std::uint8_t {
  idle = 0,
  positioning = 1,
  speed_mode = 2,
  not_initialized = 3,
  cw_blocked = 4,
  ccw_blocked = 5,
  disabled = 6,
  limits_reached = 7,
};

/// What `con` selects.
enum class Controller : std::uint8_t {
  pose = 0,                   ///< coordinated positions, started with `m`
  velocity = 1,               ///< independent velocities
  velocity_acceleration = 2,  ///< independent velocities with an acceleration ramp
};

/// What `vp` selects.
enum class VelocityProfile : std::uint8_t {
  sin_square = 0,
  ramp = 1,
};

/// Whether `code` is one of the commands above.
bool is_command_code(std::uint8_t code);
/// Whether `code` is a return code the firmware defines.
bool is_return_code(std::uint8_t code);

/// Whether Schunk's library exchanges this command in binary (the rest only in ASCII).
bool has_binary_form(Command command);
/// Whether the command's reply is text rather than numbers (`ver` answers `VER=0.0.3.1`).
bool has_text_reply(Command command);

/// The command named `name`, ignoring case (the hand echoes names in upper case, the library
/// sends them in lower case); nullopt for anything else.
std::optional<Command> command_from_name(std::string_view name);

/// The command's ASCII name in lower case, as sent: "p_min".
const char* to_string(Command command);
const char* to_string(ReturnCode code);
const char* to_string(AxisState state);

}  // namespace sdh::sdh2
