// SPDX-License-Identifier: Apache-2.0
#pragma once
// One line of a `candump -L` log: "(1700000000.123456) vcan0 02A#851D070000000000".

#include "sdh/link/can_socket.hpp"

#include <string>
#include <string_view>

namespace sdh::tools {

struct LoggedFrame {
  double time_s = 0.0;
  std::string interface;
  link::CanFrame frame;
  bool extended = false;  ///< an 8-digit (29-bit) identifier
  bool remote = false;    ///< "ID#R": no data
};

struct LogLine {
  bool ok = false;
  LoggedFrame logged;
  std::string error;  ///< what was wrong, when !ok
};

/// Parses one line; CAN FD lines ("ID##...") and anything malformed give an error naming the
/// part that was wrong.
LogLine parse_candump_line(std::string_view line);

}  // namespace sdh::tools
