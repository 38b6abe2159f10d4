// SPDX-License-Identifier: Apache-2.0
#pragma once
// The command socket's line protocol, parsed: one command per line, words separated by blanks.
//
//   close | open | cw [n] | ccw [n] | stop | status [--json] | watch | clear | dump | help
//
// Replies are `ok ...` or `err CODE message`; the codes of the errors found here are below and
// never renumbered. Parsing is allocation-free so a client thread can serve many clients.

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

namespace sdh::daemon {

enum class Verb : std::uint8_t { close, open, cw, ccw, stop, status, watch, clear, help, dump };

/// Stable codes of `err CODE message` replies (README "The command socket"). The first three
/// are found here; the others by the control thread.
enum class CommandError : std::uint8_t {
  unknown_command = 1,
  bad_argument = 2,
  line_too_long = 3,
  faulted = 4,         ///< a motion command while a fault is latched
  queue_full = 5,      ///< the turn steps would exceed the queue bound
  refused = 6,         ///< the core refused the command
  fault_persists = 7,  ///< `clear` while a fault's cause is present
  not_ready = 8,       ///< a motion command before the hand is up
  busy = 9,            ///< the queue to the control thread is full
  not_allowed = 10,    ///< a read-only connection, or one in a control slot, sent what it may not
  dump_failed = 11,    ///< `dump`: the flight recorder's file could not be written
};
const char* to_string(CommandError error);

/// Most steps one `cw n` / `ccw n` may ask for; larger bursts are refused, not trimmed.
constexpr int kMaxStepsPerCommand = 100;
/// Longest line accepted, newline excluded.
constexpr std::size_t kMaxLineBytes = 256;

struct ParsedCommand {
  Verb verb = Verb::help;
  int steps = 1;      ///< cw and ccw only
  bool json = false;  ///< status only
};

struct ParseResult {
  std::optional<ParsedCommand> command;
  CommandError error = CommandError::unknown_command;  ///< when there is no command
  /// The offending word, a view into the parsed line (empty for a blank line, which is no
  /// error and no command).
  std::string_view offending;
  bool blank = false;
};

ParseResult parse_command_line(std::string_view line);

const char* to_string(Verb verb);

}  // namespace sdh::daemon
