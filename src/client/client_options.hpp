// SPDX-License-Identifier: Apache-2.0
#pragma once
// The sdh-teleop command line: which socket, and what to do — one command for a script, watch,
// record, or the interactive view. Parsing only; nothing is connected here.

#include "pad_calibration.hpp"
#include "request.hpp"

#include <optional>
#include <string>
#include <vector>

namespace sdh::client {

enum class Mode : unsigned char {
  command,      ///< send one command, print its reply
  watch,        ///< print the telemetry lines
  record,       ///< telemetry to a CSV file
  interactive,  ///< the full-screen view and keys
  calibrate,    ///< a fingertip pad's force scale from a known weight on it, from the telemetry
};

struct ClientOptions {
  Mode mode = Mode::interactive;
  std::string socket_path;
  /// The longest wait for a reply; the daemon answers within a few control ticks.
  double timeout_s = 5.0;
  Request request;  ///< command mode; watch and record send `watch`
  std::string record_path;
  std::optional<double> record_seconds;  ///< of daemon time; none: until stopped
  PadCalibrationRequest calibration;     ///< calibrate mode
};

struct ParsedOptions {
  std::optional<ClientOptions> options;  ///< none after --help or an error
  int exit_status = 0;
  /// --help: the help text (for stdout); an error: the message and a hint (for stderr).
  std::string message;
};

/// `args` without the program name. `socket_from_env` is SDH_TELEOP_SOCKET (null when unset):
/// --socket wins over it, and it over the default path.
ParsedOptions parse_client_options(const std::vector<std::string>& args, const char* socket_from_env);

}  // namespace sdh::client
