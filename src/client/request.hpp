// SPDX-License-Identifier: Apache-2.0
#pragma once
// The commands the client sends to sdh-teleopd (README, "The command socket"), as values, and
// each one's line on the wire.

#include <cstdint>
#include <string>

namespace sdh::client {

enum class Verb : std::uint8_t { close, open, cw, ccw, stop, status, watch, clear, help, dump };

/// The protocol's bound on the steps of one `cw n` / `ccw n`; the daemon refuses larger bursts.
constexpr int kMaxStepsPerTurnCommand = 100;

struct Request {
  Verb verb = Verb::help;
  int steps = 1;      ///< cw and ccw: 1..kMaxStepsPerTurnCommand
  bool json = false;  ///< status only

  bool operator==(const Request&) const = default;
};

const char* to_string(Verb verb);
/// True for the commands that turn the object.
bool is_turn(Verb verb);
/// The command as the daemon reads it, newline included: "cw 3\n", "status --json\n".
std::string to_line(const Request& request);

}  // namespace sdh::client
