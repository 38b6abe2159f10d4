// SPDX-License-Identifier: Apache-2.0
#include "reply.hpp"

#include <array>
#include <charconv>
#include <string>

namespace sdh::client {

namespace {

/// "word" alone or "word rest": the rest after one blank, or nothing when `line` is not that.
bool split_word(std::string_view line, std::string_view word, std::string_view& rest) {
  if (!line.starts_with(word)) return false;
  if (line.size() == word.size()) {
    rest = {};
    return true;
  }
  if (line[word.size()] != ' ') return false;
  rest = line.substr(word.size() + 1);
  return true;
}

}  // namespace

DaemonLine classify_line(std::string_view line) {
  if (line.starts_with('{')) return {LineKind::telemetry, line, 0};
  std::string_view rest;
  if (split_word(line, "ok", rest)) return {LineKind::ok, rest, 0};
  if (split_word(line, "err", rest)) {
    int code = 0;
    const auto [end, ec] = std::from_chars(rest.data(), rest.data() + rest.size(), code);
    const std::size_t digits = static_cast<std::size_t>(end - rest.data());
    if (ec == std::errc{} && digits > 0 && code > 0 && (digits == rest.size() || rest[digits] == ' ')) {
      const std::string_view message = digits == rest.size() ? std::string_view{} : rest.substr(digits + 1);
      return {LineKind::err, message, code};
    }
  }
  return {LineKind::unexpected, line, 0};
}

const char* error_code_name(int code) {
  // Indexed by code; README, "The command socket".
  static constexpr std::array<const char*, 12> kNames{
      "unknown", "unknown_command", "bad_argument", "line_too_long", "faulted",     "queue_full",
      "refused", "fault_persists",  "not_ready",    "busy",          "not_allowed", "dump_failed",
  };
  return code > 0 && code < static_cast<int>(kNames.size()) ? kNames[code] : "unknown";
}

bool ok_answers(const Request& request, std::string_view ok_text) {
  std::string_view rest;
  switch (request.verb) {
    case Verb::close:
    case Verb::open:
    case Verb::stop:
    case Verb::watch:
    case Verb::clear:
    case Verb::dump: return split_word(ok_text, to_string(request.verb), rest);
    case Verb::cw:
    case Verb::ccw:
      // "cw N queued=Q": N must be the steps asked for, or the reply belongs to another command.
      return split_word(ok_text, to_string(request.verb), rest) &&
             split_word(rest, std::to_string(request.steps), rest) && rest.starts_with("queued=");
    case Verb::status: return request.json ? ok_text.starts_with('{') : ok_text.starts_with("state=");
    case Verb::help:
      // The list of commands, which starts with the first of them.
      return split_word(ok_text, "close", rest);
  }
  return false;
}

}  // namespace sdh::client
