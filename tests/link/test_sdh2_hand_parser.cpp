// SPDX-License-Identifier: Apache-2.0
// The hand-side request parser, against requests written by hand from the protocol reference.
#include "sdh/link/sdh2_hand_parser.hpp"

#include "bytes.hpp"

#include <catch2/catch.hpp>

#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace sdh::sdh2;
using namespace sdh::test;

namespace {

// The reference's worked example: p = [0, -10, 10, -10, 10, -10, 10].
const Bytes kWritePositions = hex("85 1d 07 00000000 000020c1 00002041 000020c1 00002041 000020c1 00002041");
const Bytes kReadPositions = hex("83 01 00");

std::string describe(const ReceivedRequest& r) {
  std::ostringstream s;
  s << (r.encoding == Encoding::binary ? "binary " : "ascii ") << (r.command ? to_string(*r.command) : "-") << ' '
    << to_string(r.error);
  if (r.axis != kAllAxes) s << " axis " << int(r.axis);
  s << " [";
  for (std::size_t i = 0; i < r.value_count; ++i) s << (i ? "," : "") << r.values[i];
  s << ']';
  return s.str();
}

std::vector<std::string> parse(RequestParser& parser, const Bytes& stream, const std::vector<std::size_t>& chunks) {
  std::vector<std::string> out;
  std::size_t at = 0, k = 0;
  ReceivedRequest request;
  while (at < stream.size()) {
    const std::size_t n = std::min(chunks[k++ % chunks.size()], stream.size() - at);
    at += parser.feed(std::span(stream).subspan(at, n));
    while (parser.next(request)) out.push_back(describe(request));
  }
  return out;
}

std::vector<std::string> parse_whole(RequestParser& parser, const Bytes& stream) {
  return parse(parser, stream, {stream.size() + 1});
}

void check_accounting(const RequestParser& parser) {
  const RequestCounters c = parser.counters();
  CHECK(c.frames.bytes_fed == c.frames.bytes_in_frames + c.frames.bytes_dropped + parser.pending_bytes());
  CHECK(c.frames.lines == c.ascii_requests + c.empty_lines);
  CHECK(c.frames.binary_messages == c.binary_requests);
}

// What Schunk's library sends on connecting and then in a session, in one stream.
const Bytes kSession = ascii(" \r\n") + ascii("ver\r\n") + ascii("vlim\r\n") + ascii("con=1\r\n") + kReadPositions +
                       kWritePositions + ascii("p(3)=12.5\r\n") + ascii("m\r\n") + hex("84 01 00") +
                       ascii("power=0,0,0,0,0,0,0\r\n") + ascii("p(3)\r\n");

const std::vector<std::string> kSessionRequests{
    "ascii ver ok []",
    "ascii vlim ok []",
    "ascii con ok [1]",
    "binary pos ok []",
    "binary p ok [0,-10,10,-10,10,-10,10]",
    "ascii p ok axis 3 [12.5]",
    "ascii m ok []",
    "binary state ok []",
    "ascii power ok [0,0,0,0,0,0,0]",
    "ascii p ok axis 3 []",
};

}  // namespace

TEST_CASE("the hand reads the library's requests in every chunking", "[sdh2][hand_parser]") {
  SECTION("all at once") {
    RequestParser parser;
    CHECK(parse_whole(parser, kSession) == kSessionRequests);
    CHECK(parser.counters().empty_lines == 1);  // the resync
    check_accounting(parser);
  }
  SECTION("one byte at a time") {
    RequestParser parser;
    CHECK(parse(parser, kSession, {1}) == kSessionRequests);
    check_accounting(parser);
  }
  SECTION("random splits") {
    for (unsigned seed = 1; seed <= 200; ++seed) {
      std::mt19937 rng(seed);
      std::uniform_int_distribution<std::size_t> size(1, 33);
      std::vector<std::size_t> chunks;
      for (int i = 0; i < 50; ++i) chunks.push_back(size(rng));
      RequestParser parser;
      INFO("seed " << seed);
      REQUIRE(parse(parser, kSession, chunks) == kSessionRequests);
    }
  }
}

TEST_CASE("command names are read in any case", "[sdh2][hand_parser]") {
  RequestParser parser;
  CHECK(parse_whole(parser, ascii("VLIM\r\nP_Min\r\nTemp\n")) ==
        std::vector<std::string>{"ascii vlim ok []", "ascii p_min ok []", "ascii temp ok []"});
}

TEST_CASE("binary requests with fewer values than 7 are read as sent", "[sdh2][hand_parser]") {
  RequestParser parser;
  CHECK(parse_whole(parser, hex("80 05 01 00004841")) == std::vector<std::string>{"binary v ok [12.5]"});
  // nb_valid may be below what the data bytes hold: only the valid ones count.
  CHECK(parse_whole(parser, hex("80 09 01 00004841 00004841")) == std::vector<std::string>{"binary v ok [12.5]"});
}

TEST_CASE("requests the firmware refuses are returned with its answer", "[sdh2][hand_parser]") {
  const struct {
    const char* line;
    const char* expected;
  } cases[] = {
      {"foo\r\n", "ascii - cmd_unknown []"},
      {"p=1,abc\r\n", "ascii p cmd_format_error []"},
      {"p=\r\n", "ascii p cmd_format_error []"},
      {"p=1,2,3,4,5,6,7,8,9,10\r\n", "ascii p cmd_format_error []"},
      {"p(9)=1\r\n", "ascii p index_out_of_bounds []"},
      {"p(12)\r\n", "ascii p index_out_of_bounds []"},
      {"p(x)\r\n", "ascii p cmd_format_error []"},
      {"p(1\r\n", "ascii - cmd_format_error []"},
      {"=5\r\n", "ascii - cmd_format_error []"},
      {"p=nan,0,0,0,0,0,0\r\n", "ascii p cmd_format_error []"},
  };
  for (const auto& c : cases) {
    RequestParser parser;
    INFO(c.line);
    CHECK(parse_whole(parser, ascii(c.line) + ascii("ver\r\n")) ==
          std::vector<std::string>{c.expected, "ascii ver ok []"});
    const RequestCounters counters = parser.counters();
    CHECK(counters.unknown_commands + counters.malformed_requests == 1);
    check_accounting(parser);
  }
}

TEST_CASE("a binary request with a NaN value is refused as an invalid parameter", "[sdh2][hand_parser]") {
  RequestParser parser;
  CHECK(parse_whole(parser, hex("85 1d 07 00000000 0000c07f 00002041 000020c1 00002041 000020c1 00002041")) ==
        std::vector<std::string>{"binary p invalid_parameter []"});
  CHECK(parser.counters().non_finite_requests == 1);
}

TEST_CASE("impossible binary request headers are dropped and the next request parses", "[sdh2][hand_parser]") {
  // A response's length (30), a length that is no 1 + 4k, more valid values than bytes, no such code.
  for (const char* header : {"83 1e 07", "83 02 00", "83 1d 08", "83 05 02", "ff"}) {
    RequestParser parser;
    INFO(header);
    CHECK(parse_whole(parser, hex(header) + kReadPositions) == std::vector<std::string>{"binary pos ok []"});
    CHECK(parser.counters().frames.bad_binary_headers == 1);
    check_accounting(parser);
  }
}

TEST_CASE("hand-side garbage, cut lines and overlong lines are counted", "[sdh2][hand_parser]") {
  RequestParser parser;
  const Bytes stream =
      hex("00 07") + ascii("ve") + kReadPositions + ascii(std::string(300, 'x') + "\r\n") + ascii("vlim\r\n");
  CHECK(parse(parser, stream, {3}) == std::vector<std::string>{"binary pos ok []", "ascii vlim ok []"});
  const RequestCounters c = parser.counters();
  CHECK(c.frames.garbage_bytes == 2);
  CHECK(c.frames.cut_lines == 1);
  CHECK(c.frames.overlong_lines == 1);
  check_accounting(parser);
}

TEST_CASE("a truncated binary request is dropped by discard_pending", "[sdh2][hand_parser]") {
  RequestParser parser;
  parser.feed(std::span(kWritePositions).first(17));
  ReceivedRequest r;
  CHECK_FALSE(parser.next(r));
  parser.discard_pending();
  CHECK(parser.counters().frames.discarded_partials == 1);
  CHECK(parse_whole(parser, ascii("vlim\r\n")) == std::vector<std::string>{"ascii vlim ok []"});
  check_accounting(parser);
}
