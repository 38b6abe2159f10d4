// SPDX-License-Identifier: Apache-2.0
#include "command_line.hpp"

#include <array>
#include <charconv>

namespace sdh::daemon {

namespace {

constexpr std::array<std::pair<std::string_view, Verb>, 10> kVerbs{{
    {"close", Verb::close},
    {"open", Verb::open},
    {"cw", Verb::cw},
    {"ccw", Verb::ccw},
    {"stop", Verb::stop},
    {"status", Verb::status},
    {"watch", Verb::watch},
    {"clear", Verb::clear},
    {"help", Verb::help},
    {"dump", Verb::dump},
}};

bool blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

/// Splits off the next word of `rest`; empty when there is none.
std::string_view next_word(std::string_view& rest) {
  std::size_t begin = 0;
  while (begin < rest.size() && blank(rest[begin])) ++begin;
  std::size_t end = begin;
  while (end < rest.size() && !blank(rest[end])) ++end;
  const std::string_view word = rest.substr(begin, end - begin);
  rest.remove_prefix(end);
  return word;
}

ParseResult error(CommandError e, std::string_view offending) { return {std::nullopt, e, offending, false}; }

}  // namespace

ParseResult parse_command_line(std::string_view line) {
  if (line.size() > kMaxLineBytes) return error(CommandError::line_too_long, {});
  std::string_view rest = line;
  const std::string_view word = next_word(rest);
  if (word.empty()) return {std::nullopt, CommandError::unknown_command, {}, true};

  ParsedCommand command;
  bool known = false;
  for (const auto& [name, verb] : kVerbs) {
    if (word == name) {
      command.verb = verb;
      known = true;
    }
  }
  if (!known) return error(CommandError::unknown_command, word);

  const std::string_view argument = next_word(rest);
  if (!argument.empty()) {
    if (command.verb == Verb::cw || command.verb == Verb::ccw) {
      int steps = 0;
      const auto [end, status] = std::from_chars(argument.data(), argument.data() + argument.size(), steps);
      if (status != std::errc{} || end != argument.data() + argument.size() || steps < 1 ||
          steps > kMaxStepsPerCommand) {
        return error(CommandError::bad_argument, argument);
      }
      command.steps = steps;
    } else if (command.verb == Verb::status && argument == "--json") {
      command.json = true;
    } else {
      return error(CommandError::bad_argument, argument);
    }
  }
  const std::string_view extra = next_word(rest);
  if (!extra.empty()) return error(CommandError::bad_argument, extra);
  return {command, CommandError::unknown_command, {}, false};
}

const char* to_string(Verb verb) {
  for (const auto& [name, v] : kVerbs) {
    if (v == verb) return name.data();
  }
  return "unknown";
}

const char* to_string(CommandError error) {
  switch (error) {
    case CommandError::unknown_command: return "unknown_command";
    case CommandError::bad_argument: return "bad_argument";
    case CommandError::line_too_long: return "line_too_long";
    case CommandError::faulted: return "faulted";
    case CommandError::queue_full: return "queue_full";
    case CommandError::refused: return "refused";
    case CommandError::fault_persists: return "fault_persists";
    case CommandError::not_ready: return "not_ready";
    case CommandError::busy: return "busy";
    case CommandError::not_allowed: return "not_allowed";
    case CommandError::dump_failed: return "dump_failed";
  }
  return "unknown";
}

}  // namespace sdh::daemon
