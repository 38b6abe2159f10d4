// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: arbitrary bytes as what sdh-teleopd sends the client, cut into chunks the
// input chooses: the client's line splitter, its reply classifier, the matcher that pairs
// replies with the commands sent, and the telemetry reader of `watch` lines. Nothing may crash
// or throw; every line and every overlong line is accounted for, every classified text is a
// part of its line, every reply takes exactly one waiting command, and a telemetry line gives a
// record or an error naming why.
#include "line_splitter.hpp"
#include "reply.hpp"
#include "reply_matcher.hpp"
#include "request.hpp"
#include "telemetry_record.hpp"

#include "fuzz_invariants.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

using namespace sdh::client;

using sdh::fuzz::require;
using sdh::fuzz::within;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 3) return 0;
  // Byte 0: the chunk length (0: all at once); byte 1: the line bound, small ones included so
  // that overlong lines are reached; byte 2: the commands waiting for a reply, each picked by
  // one of the following bytes. The rest is the stream.
  const std::size_t chunk = data[0];
  const std::size_t bound = data[1] < 128 ? 1 + data[1] : kMaxReceivedLineBytes;
  const std::size_t commands = data[2] % 16;
  std::size_t at = 3;
  ReplyMatcher matcher;
  for (std::size_t i = 0; i < commands && at < size; ++i, ++at) {
    const std::uint8_t b = data[at];
    Request r;
    r.verb = static_cast<Verb>(b % 9);
    if (is_turn(r.verb)) r.steps = 1 + (b >> 4) % 4;
    r.json = r.verb == Verb::status && (b & 0x80);
    matcher.sent(r);
  }
  const std::string_view stream(reinterpret_cast<const char*>(data + at), size - at);

  LineSplitter splitter(bound);
  std::size_t newlines = 0;
  for (const char c : stream) newlines += c == '\n';
  std::size_t lines = 0, overlong = 0;
  const auto on_line = [&](std::string_view line) {
    ++lines;
    require(line.size() <= bound, "a line is bounded");
    require(line.find('\n') == std::string_view::npos, "a line has no newline");
    const DaemonLine seen = classify_line(line);
    require(within(seen.text, line), "the text is a part of the line");
    require((seen.kind == LineKind::err) == (seen.error_code > 0), "only err has a code, and it is positive");
    require(error_code_name(seen.error_code) != nullptr, "every code has a name");

    const std::size_t waiting = matcher.waiting();
    const Match m = matcher.on_line(line);
    if (seen.kind == LineKind::telemetry) {
      require(m.outcome == MatchOutcome::telemetry && matcher.waiting() == waiting, "telemetry takes no command");
      const TelemetryParse t = parse_telemetry_line(line);
      require(t.record.has_value() != !t.error.empty(), "a record or why not");
    } else if (waiting == 0) {
      require(m.outcome == MatchOutcome::unsolicited && !m.request, "a reply with none waiting is unsolicited");
    } else {
      require(matcher.waiting() == waiting - 1 && m.request, "a reply takes one waiting command");
      require(m.outcome == MatchOutcome::answered || m.outcome == MatchOutcome::mismatched, "answered or not");
    }
  };
  for (std::size_t i = 0; i < stream.size();) {
    const std::size_t n = chunk == 0 ? stream.size() - i : std::min(chunk, stream.size() - i);
    overlong += splitter.feed(stream.substr(i, n), on_line);
    i += n;
    require(splitter.pending_bytes() <= bound + 1, "the pending line is bounded");
  }
  require(overlong == splitter.overlong_lines(), "overlong lines counted once");
  require(lines + overlong == newlines, "every newline ends a line or an overlong line");
  require(matcher.unanswered_turn_steps() >= 0, "steps waiting are never negative");
  return 0;
}
