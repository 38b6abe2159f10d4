// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the command socket's line protocol from both ends. Arbitrary bytes, cut into
// chunks the input chooses, through the daemon's line assembler and command parser; every line
// parsed into a command must be one the client could have sent (its own line for that command
// parses back to the same command), every refusal must name a word of the line and become an
// `err CODE` reply the client reads with that code, and every `ok` reply the daemon makes for a
// command must be one the client takes as that command's answer.
#include "command_line.hpp"
#include "control_messages.hpp"
#include "line_assembler.hpp"
#include "reply_text.hpp"

#include "reply.hpp"
#include "request.hpp"

#include "fuzz_invariants.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <string>
#include <string_view>

using sdh::fuzz::require;
using sdh::fuzz::within;

namespace {

sdh::client::Request as_request(const sdh::daemon::ParsedCommand& c) {
  return {static_cast<sdh::client::Verb>(c.verb), c.steps, c.json};
}

void check_line(std::string_view line) {
  using namespace sdh::daemon;
  const ParseResult parsed = parse_command_line(line);
  require(within(parsed.offending, line), "the offending word is a part of the line");
  if (parsed.blank) {
    require(!parsed.command, "a blank line is no command");
    return;
  }
  if (!parsed.command) {
    require(parsed.error == CommandError::unknown_command || parsed.error == CommandError::bad_argument ||
                parsed.error == CommandError::line_too_long,
            "the parser refuses with its own codes");
    require(parsed.error == CommandError::line_too_long ? line.size() > kMaxLineBytes : !parsed.offending.empty(),
            "a refusal names the word, or the line is too long");
    const std::string reply = parse_error_reply(parsed);
    require(!reply.empty() && reply.back() == '\n', "a reply is one line");
    const std::string_view reply_line(reply.data(), reply.size() - 1);
    require(reply_line.find('\n') == std::string_view::npos, "a reply is one line");
    const sdh::client::DaemonLine seen = sdh::client::classify_line(reply_line);
    require(seen.kind == sdh::client::LineKind::err, "the client reads a refusal as err");
    require(seen.error_code == static_cast<int>(parsed.error), "the client reads the refusal's code");
    return;
  }
  const ParsedCommand& c = *parsed.command;
  require(c.steps >= 1 && c.steps <= kMaxStepsPerCommand, "steps in range");
  require(c.steps == 1 || c.verb == Verb::cw || c.verb == Verb::ccw, "steps only for cw and ccw");
  require(!c.json || c.verb == Verb::status, "--json only for status");

  // The client's own line for this command says the same.
  const sdh::client::Request request = as_request(c);
  std::string sent = sdh::client::to_line(request);
  require(!sent.empty() && sent.back() == '\n', "the client's line ends with a newline");
  sent.pop_back();
  const ParseResult again = parse_command_line(sent);
  require(again.command && again.command->verb == c.verb && again.command->steps == c.steps &&
              again.command->json == c.json,
          "the client's line parses to the same command");

  // The daemon's ok reply is the answer the client waits for.
  std::string reply;
  switch (c.verb) {
    case Verb::help: reply = help_reply(); break;
    case Verb::watch: reply = watch_reply(); break;
    case Verb::status: return;  // made from telemetry; the reply tests cover it
    default: {
      OperatorReply r;
      r.verb = c.verb;
      r.ok = true;
      r.steps = c.steps;
      r.queued = c.steps;
      reply = operator_reply(r);
    }
  }
  require(!reply.empty() && reply.back() == '\n', "a reply ends with a newline");
  const sdh::client::DaemonLine seen = sdh::client::classify_line(std::string_view(reply.data(), reply.size() - 1));
  require(seen.kind == sdh::client::LineKind::ok, "the client reads ok");
  require(sdh::client::ok_answers(request, seen.text), "the client takes the ok as its command's answer");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  // Byte 0 is the chunk length the stream arrives in (0: all at once), the rest is the stream.
  const std::size_t chunk = data[0];
  const std::span<const char> stream(reinterpret_cast<const char*>(data + 1), size - 1);
  sdh::daemon::LineAssembler assembler;
  std::size_t newlines = 0;
  for (const char c : stream) newlines += c == '\n';
  std::size_t lines = 0;
  const auto on_line = [&](std::string_view line, bool too_long) {
    ++lines;
    require(!too_long || line.empty(), "a line too long is given empty");
    require(line.size() <= sdh::daemon::kMaxLineBytes + 1, "a line is bounded");
    require(line.find('\n') == std::string_view::npos, "a line has no newline");
    if (!too_long) check_line(line);
  };
  for (std::size_t at = 0; at < stream.size();) {
    const std::size_t n = chunk == 0 ? stream.size() - at : std::min(chunk, stream.size() - at);
    assembler.feed(stream.subspan(at, n), on_line);
    at += n;
    require(assembler.pending() <= sdh::daemon::kMaxLineBytes + 1, "the pending line is bounded");
  }
  require(lines == newlines, "one line per newline");
  // A line longer than the assembler passes on still goes through the parser unharmed.
  if (newlines == 0) check_line(std::string_view(stream.data(), stream.size()));
  return 0;
}
