// SPDX-License-Identifier: Apache-2.0
// The client's line splitter: lines in any chunking, CRLF, and the bound on a line's length.
#include "line_splitter.hpp"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using namespace sdh::client;

namespace {

/// Feeds `chunks` in order and collects the lines.
std::vector<std::string> split(LineSplitter& s, const std::vector<std::string>& chunks) {
  std::vector<std::string> lines;
  for (const std::string& c : chunks) s.feed(c, [&](std::string_view line) { lines.emplace_back(line); });
  return lines;
}

}  // namespace

TEST_CASE("lines come out whole however the bytes are chunked", "[client][lines]") {
  const std::string stream = "ok close\n{\"tick\":1}\nerr 6 refused\n";
  LineSplitter whole;
  const std::vector<std::string> expected{"ok close", "{\"tick\":1}", "err 6 refused"};
  CHECK(split(whole, {stream}) == expected);

  for (std::size_t cut = 1; cut < stream.size(); ++cut) {
    LineSplitter s;
    CHECK(split(s, {stream.substr(0, cut), stream.substr(cut)}) == expected);
  }
  LineSplitter bytewise;
  std::vector<std::string> bytes;
  for (const char c : stream) bytes.emplace_back(1, c);
  CHECK(split(bytewise, bytes) == expected);
}

TEST_CASE("a carriage return before the newline is dropped, one elsewhere is kept", "[client][lines]") {
  LineSplitter s;
  CHECK(split(s, {"ok open\r\n", "ok a\rb\n", "\r\n"}) == std::vector<std::string>{"ok open", "ok a\rb", ""});
}

TEST_CASE("an unfinished line waits for its newline", "[client][lines]") {
  LineSplitter s;
  CHECK(split(s, {"ok cw 1 que"}).empty());
  CHECK(s.pending_bytes() == 11);
  CHECK(split(s, {"ued=1\n"}) == std::vector<std::string>{"ok cw 1 queued=1"});
  CHECK(s.pending_bytes() == 0);
  split(s, {"ok st"});
  s.reset();
  CHECK(split(s, {"ok stop cancelled=0\n"}) == std::vector<std::string>{"ok stop cancelled=0"});
}

TEST_CASE("an overlong line is skipped to its newline and counted, the next line parses", "[client][lines]") {
  LineSplitter s(8);
  CHECK(split(s, {"12345678\n"}) == std::vector<std::string>{"12345678"});    // exactly the bound
  CHECK(split(s, {"12345678\r\n"}) == std::vector<std::string>{"12345678"});  // the \r is not counted
  CHECK(s.overlong_lines() == 0);

  std::vector<std::string> lines;
  const auto keep = [&](std::string_view line) { lines.emplace_back(line); };
  CHECK(s.feed("123456789\nok\n", keep) == 1);
  CHECK(lines == std::vector<std::string>{"ok"});
  // Across chunks: the buffer never holds more than the bound while skipping.
  lines.clear();
  CHECK(s.feed("abcdef", keep) == 0);
  CHECK(s.feed("ghijkl", keep) == 0);
  CHECK(s.pending_bytes() == 0);
  CHECK(s.feed("mnop\nnext\n", keep) == 1);
  CHECK(lines == std::vector<std::string>{"next"});
  CHECK(s.overlong_lines() == 2);
}
