// SPDX-License-Identifier: Apache-2.0
// The host's reply parser, against replies written by hand from the protocol reference, in
// every chunking, and against every kind of bad input.
#include "sdh/link/sdh2_parser.hpp"

#include "bytes.hpp"

#include <catch2/catch.hpp>

#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace sdh::sdh2;
using namespace sdh::test;
using Catch::Detail::Approx;

namespace {

// The reply to a binary `pos` read: angles 0, -10, 10, -10, 10, -10, 10, status ok.
const Bytes kPosReply = hex("83 1e 07 00 00000000 000020c1 00002041 000020c1 00002041 000020c1 00002041");
// `state`: 0 idle, 1 positioning, 1, 0, 0, 6 disabled, 7 limits reached.
const Bytes kStateReply = hex("84 1e 07 00 00000000 0000803f 0000803f 00000000 00000000 0000c040 0000e040");
// A binary `p` write refused with status 24 (range error), no valid values.
const Bytes kRefusedReply = hex("85 1e 00 18 00000000 00000000 00000000 00000000 00000000 00000000 00000000");

std::string describe(const Reply& r) {
  std::ostringstream s;
  s << (r.kind == ReplyKind::binary ? "binary" : r.kind == ReplyKind::ascii ? "ascii" : "error");
  if (r.kind != ReplyKind::error) s << ' ' << to_string(r.command);
  s << ' ' << to_string(r.status);
  if (r.axis != kAllAxes) s << " axis " << int(r.axis);
  s << " [";
  for (std::size_t i = 0; i < r.value_count; ++i) s << (i ? "," : "") << r.values[i];
  s << ']';
  if (r.text_length > 0) s << " '" << r.text_view() << '\'';
  if (r.non_finite_mask != 0) s << " non-finite " << int(r.non_finite_mask);
  return s.str();
}

// Feeds `stream` in chunks of the given sizes (cycled), collecting every reply on the way.
std::vector<std::string> parse(ReplyParser& parser, const Bytes& stream, const std::vector<std::size_t>& chunks) {
  std::vector<std::string> out;
  std::size_t at = 0, k = 0;
  Reply reply;
  while (at < stream.size()) {
    const std::size_t n = std::min(chunks[k++ % chunks.size()], stream.size() - at);
    at += parser.feed(std::span(stream).subspan(at, n));
    while (parser.next(reply)) out.push_back(describe(reply));
  }
  return out;
}

std::vector<std::string> parse_whole(ReplyParser& parser, const Bytes& stream) {
  return parse(parser, stream, {stream.size() + 1});
}

// Every byte fed is in a frame, dropped or pending; every line is accounted for once.
void check_accounting(const ReplyParser& parser) {
  const ReplyCounters c = parser.counters();
  CHECK(c.frames.bytes_fed == c.frames.bytes_in_frames + c.frames.bytes_dropped + parser.pending_bytes());
  CHECK(c.frames.lines == c.ascii_replies + c.error_replies + c.debug_lines + c.empty_lines + c.malformed_lines +
                              c.unknown_names + c.bad_number_lines);
  CHECK(c.frames.binary_messages == c.binary_replies);
}

// A session's worth of replies of every kind, with debug output and blank lines between them.
const Bytes kSession =
    ascii("@Enabling all axis\r\n") + ascii("VER=0.0.3.1\r\n") + ascii("VLIM=83,140,200,140,200,140,200\r\n") +
    kPosReply + ascii("P_MIN=0.0,-90.0,-90.0,-90.0,-90.0,-90.0,-90.0\r\n") + kStateReply + ascii("\r\n") +
    ascii("M=4.51\r\n") + ascii("E24\r\n") + kRefusedReply + ascii("P(3)=12.5\r\n") +
    ascii("TEMP=38.5,37.2,36.9,38.0,37.7,37.1,36.5,45.2,40.1\n") + kPosReply + ascii("POWER=0,0,0,0,0,0,0\r\n");

const std::vector<std::string> kSessionReplies{
    "ascii ver ok [] '0.0.3.1'",
    "ascii vlim ok [83,140,200,140,200,140,200] '83,140,200,140,200,140,200'",
    "binary pos ok [0,-10,10,-10,10,-10,10]",
    "ascii p_min ok [0,-90,-90,-90,-90,-90,-90] '0.0,-90.0,-90.0,-90.0,-90.0,-90.0,-90.0'",
    "binary state ok [0,1,1,0,0,6,7]",
    "ascii m ok [4.51] '4.51'",
    "error range_error []",
    "binary p range_error []",
    "ascii p ok axis 3 [12.5] '12.5'",
    "ascii temp ok [38.5,37.2,36.9,38,37.7,37.1,36.5,45.2,40.1] '38.5,37.2,36.9,38.0,37.7,37.1,36.5,45.2,40.1'",
    "binary pos ok [0,-10,10,-10,10,-10,10]",
    "ascii power ok [0,0,0,0,0,0,0] '0,0,0,0,0,0,0'",
};

}  // namespace

TEST_CASE("a binary response: code, data bytes, valid values, status, 7 floats", "[sdh2][parser]") {
  ReplyParser parser;
  REQUIRE(kPosReply.size() == 32);
  parser.feed(kPosReply);
  Reply r;
  REQUIRE(parser.next(r));
  CHECK(r.kind == ReplyKind::binary);
  CHECK(r.command == Command::pos);
  CHECK(r.status == ReturnCode::ok);
  CHECK(r.value_count == 7);
  CHECK(r.values[0] == 0.0);
  CHECK(r.values[1] == -10.0);
  CHECK(r.values[6] == 10.0);
  CHECK(r.non_finite_mask == 0);
  CHECK_FALSE(parser.next(r));
  CHECK(parser.counters().binary_replies == 1);
  CHECK(parser.pending_bytes() == 0);
  check_accounting(parser);
}

TEST_CASE("a binary response with fewer valid values keeps only those", "[sdh2][parser]") {
  ReplyParser parser;
  // All 32 bytes, but nb_valid_parameters = 2: the rest are not values.
  parser.feed(hex("81 1e 02 00 0000803f 000080bf 00002041 00002041 00002041 00002041 00002041"));
  Reply r;
  REQUIRE(parser.next(r));
  CHECK(describe(r) == "binary vel ok [1,-1]");
  CHECK(r.values[2] == 0.0);
  // A shorter message whose length field says so: 2 + 6 bytes, one value.
  parser.feed(hex("87 06 01 00 00009040"));
  REQUIRE(parser.next(r));
  CHECK(describe(r) == "binary m ok [4.5]");
  // And one with no values at all.
  parser.feed(hex("88 02 00 00"));
  REQUIRE(parser.next(r));
  CHECK(describe(r) == "binary stop ok []");
  check_accounting(parser);
}

TEST_CASE("a binary status other than ok is delivered with its code", "[sdh2][parser]") {
  ReplyParser parser;
  parser.feed(kRefusedReply);
  Reply r;
  REQUIRE(parser.next(r));
  CHECK(r.command == Command::p);
  CHECK(r.status == ReturnCode::range_error);
  CHECK(r.value_count == 0);
}

TEST_CASE("NaN and infinite binary values are flagged, among the valid ones only", "[sdh2][parser]") {
  ReplyParser parser;
  // value 2 is NaN (7fc00000), value 5 is +inf (7f800000).
  parser.feed(hex("83 1e 07 00 00000000 000020c1 0000c07f 000020c1 00002041 0000807f 00002041"));
  Reply r;
  REQUIRE(parser.next(r));
  CHECK(r.non_finite_mask == ((1 << 2) | (1 << 5)));
  CHECK(r.values[1] == -10.0);
  CHECK(parser.counters().non_finite_replies == 1);
  // A NaN beyond nb_valid_parameters (here 1) is not a value.
  parser.feed(hex("83 1e 01 00 0000803f 0000c07f 00000000 00000000 00000000 00000000 00000000"));
  REQUIRE(parser.next(r));
  CHECK(r.non_finite_mask == 0);
  CHECK(describe(r) == "binary pos ok [1]");
  CHECK(parser.counters().non_finite_replies == 1);
}

TEST_CASE("ASCII replies from the reference", "[sdh2][parser]") {
  ReplyParser parser;
  CHECK(parse_whole(parser, ascii("VER=0.0.3.1\r\n")) == std::vector<std::string>{"ascii ver ok [] '0.0.3.1'"});
  CHECK(parse_whole(parser, ascii("VLIM=83,140,200,140,200,140,200\r\n")) ==
        std::vector<std::string>{"ascii vlim ok [83,140,200,140,200,140,200] '83,140,200,140,200,140,200'"});
  CHECK(parse_whole(parser, ascii("M=4.51\r\n")) == std::vector<std::string>{"ascii m ok [4.51] '4.51'"});
  CHECK(parse_whole(parser, ascii("POWER=0,0,0,0,0,0,0\r\n")) ==
        std::vector<std::string>{"ascii power ok [0,0,0,0,0,0,0] '0,0,0,0,0,0,0'"});
  CHECK(parse_whole(parser, ascii("P(3)=12.5\r\n")) == std::vector<std::string>{"ascii p ok axis 3 [12.5] '12.5'"});
  CHECK(parse_whole(parser, ascii("NUMAXIS=7\n")) == std::vector<std::string>{"ascii numaxis ok [7] '7'"});
  // A bare name, and a text reply that happens to be a number.
  CHECK(parse_whole(parser, ascii("STOP\r\n")) == std::vector<std::string>{"ascii stop ok []"});
  CHECK(parse_whole(parser, ascii("SN=1234\r\n")) == std::vector<std::string>{"ascii sn ok [1234] '1234'"});
  CHECK(parse_whole(parser, ascii("VER_DATE=2011-02-08\r\n")) ==
        std::vector<std::string>{"ascii ver_date ok [] '2011-02-08'"});
  CHECK(parser.counters().ascii_replies == 9);
  check_accounting(parser);
}

TEST_CASE("the nine temperatures are all read", "[sdh2][parser]") {
  ReplyParser parser;
  parser.feed(ascii("TEMP=38.5,37.2,36.9,38.0,37.7,37.1,36.5,45.2,40.1\r\n"));
  Reply r;
  REQUIRE(parser.next(r));
  CHECK(r.command == Command::temp);
  REQUIRE(r.value_count == 9);
  CHECK(r.values[7] == Approx(45.2));  // the controller
  CHECK(r.values[8] == Approx(40.1));  // the PCB
}

TEST_CASE("E<n> is an error reply with the firmware's code", "[sdh2][parser]") {
  ReplyParser parser;
  CHECK(parse_whole(parser, ascii("E13\r\n")) == std::vector<std::string>{"error cmd_unknown []"});
  CHECK(parse_whole(parser, ascii("E24\r\n")) == std::vector<std::string>{"error range_error []"});
  CHECK(parse_whole(parser, ascii("E28\r\n")) == std::vector<std::string>{"error axis_disabled []"});
  CHECK(parse_whole(parser, ascii("E29 over temperature\r\n")) ==
        std::vector<std::string>{"error over_temperature [] 'over temperature'"});
  CHECK(parse_whole(parser, ascii("E36\r\n")) == std::vector<std::string>{"error unknown_error []"});
  CHECK(parser.counters().error_replies == 5);
}

TEST_CASE("E<n> with an impossible n, or not a number, is malformed", "[sdh2][parser]") {
  for (const char* line : {"E0\r\n", "E37\r\n", "E999\r\n", "E1234\r\n", "E2x\r\n", "E24=1\r\n"}) {
    ReplyParser parser;
    INFO(line);
    CHECK(parse_whole(parser, ascii(line) + ascii("M=1\r\n")) == std::vector<std::string>{"ascii m ok [1] '1'"});
    CHECK(parser.counters().malformed_lines == 1);
    CHECK(parser.counters().error_replies == 0);
  }
}

TEST_CASE("debug lines and blank lines are skipped and counted", "[sdh2][parser]") {
  ReplyParser parser;
  const auto out = parse_whole(parser, ascii("@Enabling all axis\r\n@max distance=45.06, T=4.51s, num_points: 451\r\n"
                                             "\r\n   \r\nM=4.51\r\n"));
  CHECK(out == std::vector<std::string>{"ascii m ok [4.51] '4.51'"});
  CHECK(parser.counters().debug_lines == 2);
  CHECK(parser.counters().empty_lines == 2);
  check_accounting(parser);
}

TEST_CASE("a session of mixed replies parses the same in every chunking", "[sdh2][parser]") {
  SECTION("all at once") {
    ReplyParser parser;
    CHECK(parse_whole(parser, kSession) == kSessionReplies);
    CHECK(parser.counters().debug_lines == 1);
    CHECK(parser.counters().empty_lines == 1);
    check_accounting(parser);
  }
  SECTION("one byte at a time") {
    ReplyParser parser;
    CHECK(parse(parser, kSession, {1}) == kSessionReplies);
    CHECK(parser.pending_bytes() == 0);
    check_accounting(parser);
  }
  SECTION("CAN frames of 8 bytes") {
    ReplyParser parser;
    CHECK(parse(parser, kSession, {8}) == kSessionReplies);
  }
  SECTION("random splits") {
    for (unsigned seed = 1; seed <= 200; ++seed) {
      std::mt19937 rng(seed);
      std::uniform_int_distribution<std::size_t> size(1, 40);
      std::vector<std::size_t> chunks;
      for (int i = 0; i < 64; ++i) chunks.push_back(size(rng));
      ReplyParser parser;
      INFO("seed " << seed);
      REQUIRE(parse(parser, kSession, chunks) == kSessionReplies);
      check_accounting(parser);
    }
  }
  SECTION("the session three times in one feed") {
    ReplyParser parser;
    std::vector<std::string> three;
    for (int i = 0; i < 3; ++i) three.insert(three.end(), kSessionReplies.begin(), kSessionReplies.end());
    CHECK(parse_whole(parser, kSession + kSession + kSession) == three);
  }
}

TEST_CASE("control bytes before a reply are garbage, and the reply still parses", "[sdh2][parser]") {
  ReplyParser parser;
  CHECK(parse_whole(parser, hex("00 01 1b 7f") + ascii("M=4.51\r\n")) ==
        std::vector<std::string>{"ascii m ok [4.51] '4.51'"});
  CHECK(parser.counters().frames.garbage_bytes == 4);
  CHECK(parser.counters().frames.cut_lines == 0);
  check_accounting(parser);
}

TEST_CASE("a control byte inside a line drops the part before it", "[sdh2][parser]") {
  ReplyParser parser;
  // Debris ending in a control byte, glued in front of a good line, costs only the debris.
  CHECK(parse_whole(parser, ascii("AB") + hex("00") + ascii("VLIM=1,2,3,4,5,6,7\r\n")) ==
        std::vector<std::string>{"ascii vlim ok [1,2,3,4,5,6,7] '1,2,3,4,5,6,7'"});
  CHECK(parser.counters().frames.garbage_bytes == 1);
  CHECK(parser.counters().frames.cut_lines == 1);
  CHECK(parser.counters().frames.bytes_dropped == 3);
  check_accounting(parser);
}

TEST_CASE("printable garbage ending its own line is one malformed line", "[sdh2][parser]") {
  ReplyParser parser;
  CHECK(parse_whole(parser, ascii("xq#!zz\r\n") + kPosReply) ==
        std::vector<std::string>{"binary pos ok [0,-10,10,-10,10,-10,10]"});
  CHECK(parser.counters().malformed_lines == 1);
  check_accounting(parser);
}

TEST_CASE("impossible binary headers lose their first byte and the scan moves on", "[sdh2][parser]") {
  SECTION("bytes that are no command code") {
    ReplyParser parser;
    CHECK(parse_whole(parser, hex("ff fe ac") + kPosReply) ==
          std::vector<std::string>{"binary pos ok [0,-10,10,-10,10,-10,10]"});
    CHECK(parser.counters().frames.bad_binary_headers == 3);
    check_accounting(parser);
  }
  SECTION("a status that is no return code") {
    ReplyParser parser;
    // 83 1e 07 25: status 37 does not exist. The 83 is dropped, 1e and 07 are control bytes,
    // 25 ('%') starts a line that the pos reply's first byte cuts.
    CHECK(parse_whole(parser, hex("83 1e 07 25") + kPosReply) ==
          std::vector<std::string>{"binary pos ok [0,-10,10,-10,10,-10,10]"});
    CHECK(parser.counters().frames.bad_binary_headers == 1);
    CHECK(parser.counters().frames.garbage_bytes == 2);
    CHECK(parser.counters().frames.cut_lines == 1);
    check_accounting(parser);
  }
  SECTION("more valid values than the message carries") {
    ReplyParser parser;
    CHECK(parse_whole(parser, hex("87 06 02 00") + kPosReply) ==
          std::vector<std::string>{"binary pos ok [0,-10,10,-10,10,-10,10]"});
    CHECK(parser.counters().frames.bad_binary_headers == 1);
  }
}

TEST_CASE("binary messages of impossible length are refused", "[sdh2][parser]") {
  // 29 data bytes is a request's length, 32 would carry an RS232 CRC, 40 is too long.
  for (const char* header : {"83 1d 07 00", "83 20 07 00", "83 28 07 00", "83 00 00 00", "83 1f 07 00"}) {
    ReplyParser parser;
    INFO(header);
    CHECK(parse_whole(parser, hex(header) + kStateReply) ==
          std::vector<std::string>{"binary state ok [0,1,1,0,0,6,7]"});
    CHECK(parser.counters().frames.bad_binary_headers == 1);
    CHECK(parser.counters().binary_replies == 1);
    check_accounting(parser);
  }
}

TEST_CASE("a binary message inside an ASCII line cuts the line and is read", "[sdh2][parser]") {
  ReplyParser parser;
  const auto out = parse_whole(parser, ascii("VLIM=83,1") + kPosReply + ascii("40,200\r\n") + ascii("M=1\r\n"));
  CHECK(out == std::vector<std::string>{"binary pos ok [0,-10,10,-10,10,-10,10]", "ascii m ok [1] '1'"});
  CHECK(parser.counters().frames.cut_lines == 1);
  CHECK(parser.counters().malformed_lines == 1);  // "40,200"
  check_accounting(parser);
}

TEST_CASE("a truncated binary message waits, and is dropped by discard_pending", "[sdh2][parser]") {
  ReplyParser parser;
  const Bytes first_part(kPosReply.begin(), kPosReply.begin() + 20);
  parser.feed(first_part);
  Reply r;
  CHECK_FALSE(parser.next(r));
  CHECK(parser.pending_bytes() == 20);
  parser.discard_pending();
  CHECK(parser.pending_bytes() == 0);
  CHECK(parser.counters().frames.discarded_partials == 1);
  CHECK(parser.counters().frames.bytes_dropped == 20);
  CHECK(parse_whole(parser, kStateReply) == std::vector<std::string>{"binary state ok [0,1,1,0,0,6,7]"});
  check_accounting(parser);
  parser.discard_pending();  // nothing pending: not counted
  CHECK(parser.counters().frames.discarded_partials == 1);
}

TEST_CASE("a truncated ASCII line glued to the next is one bad line and the one after parses", "[sdh2][parser]") {
  ReplyParser parser;
  const auto out =
      parse_whole(parser, ascii("VLIM=83,14") + ascii("VLIM=83,140,200,140,200,140,200\r\n") + ascii("M=4.51\r\n"));
  CHECK(out == std::vector<std::string>{"ascii m ok [4.51] '4.51'"});
  CHECK(parser.counters().bad_number_lines == 1);
  check_accounting(parser);
}

TEST_CASE("values that are not numbers, or too many, make a bad line", "[sdh2][parser]") {
  for (const char* line : {"VLIM=83,abc,200\r\n", "POS=nan,0,0,0,0,0,0\r\n", "POS=inf\r\n", "VLIM=\r\n",
                           "P=1,2,3,4,5,6,7,8,9,10\r\n", "M=4.51s\r\n", "P=1,,2\r\n"}) {
    ReplyParser parser;
    INFO(line);
    CHECK(parse_whole(parser, ascii(line) + kPosReply) ==
          std::vector<std::string>{"binary pos ok [0,-10,10,-10,10,-10,10]"});
    CHECK(parser.counters().bad_number_lines == 1);
    check_accounting(parser);
  }
}

TEST_CASE("lines not shaped like a reply are malformed and unknown names are counted apart", "[sdh2][parser]") {
  for (const char* line :
       {"vlim=1,2\r\n", "=1\r\n", "P(7)=1\r\n", "P(x)=1\r\n", "P(3=1\r\n", "1,2,3\r\n", "VLIM 1\r\n"}) {
    ReplyParser parser;
    INFO(line);
    CHECK(parse_whole(parser, ascii(line) + ascii("M=1\r\n")) == std::vector<std::string>{"ascii m ok [1] '1'"});
    CHECK(parser.counters().malformed_lines == 1);
    check_accounting(parser);
  }
  ReplyParser parser;
  CHECK(parse_whole(parser, ascii("FOO=1\r\nOK\r\nM=1\r\n")) == std::vector<std::string>{"ascii m ok [1] '1'"});
  CHECK(parser.counters().unknown_names == 2);
}

TEST_CASE("an overlong line is dropped up to its end and the next reply parses", "[sdh2][parser]") {
  SECTION("ended by a newline") {
    ReplyParser parser;
    const auto out = parse(parser, ascii("@" + std::string(400, 'x') + "\r\n") + ascii("M=4.51\r\n"), {7});
    CHECK(out == std::vector<std::string>{"ascii m ok [4.51] '4.51'"});
    CHECK(parser.counters().frames.overlong_lines == 1);
    CHECK(parser.counters().debug_lines == 0);
    check_accounting(parser);
  }
  SECTION("ended by a binary message") {
    ReplyParser parser;
    CHECK(parse_whole(parser, ascii(std::string(300, 'A')) + kPosReply) ==
          std::vector<std::string>{"binary pos ok [0,-10,10,-10,10,-10,10]"});
    CHECK(parser.counters().frames.overlong_lines == 1);
    check_accounting(parser);
  }
  SECTION("256 characters is still a line") {
    ReplyParser parser;
    const std::string debug = "@" + std::string(255, 'y');
    parse_whole(parser, ascii(debug + "\n"));
    CHECK(parser.counters().debug_lines == 1);
    CHECK(parser.counters().frames.overlong_lines == 0);
  }
  SECTION("carriage returns count towards the bound") {
    ReplyParser parser;
    parse_whole(parser, ascii(std::string(1000, '\r')) + ascii("M=1\r\n"));
    CHECK(parser.counters().frames.overlong_lines == 1);
  }
}

TEST_CASE("long reply text is kept up to its bound and flagged", "[sdh2][parser]") {
  ReplyParser parser;
  parser.feed(ascii("VER_DATE=" + std::string(150, 'd') + "\r\n"));
  Reply r;
  REQUIRE(parser.next(r));
  CHECK(r.text_truncated);
  CHECK(r.text_length == kMaxReplyTextBytes);
  CHECK(r.text_view() == std::string(kMaxReplyTextBytes, 'd'));
  parser.feed(ascii("VER=0.0.3.1\r\n"));
  REQUIRE(parser.next(r));
  CHECK_FALSE(r.text_truncated);
  CHECK(r.values[0] == 0.0);  // nothing of the version's partial number is left behind
}

TEST_CASE("feed takes only what fits, and the rest can follow", "[sdh2][parser]") {
  ReplyParser parser;
  Bytes lots;
  for (int i = 0; i < 100; ++i) lots = lots + kPosReply;  // 3200 bytes
  const std::size_t taken = parser.feed(lots);
  CHECK(taken == Framer::kInputCapacity);
  CHECK(parser.free_space() == 0);
  Reply r;
  int replies = 0;
  while (parser.next(r)) ++replies;
  CHECK(replies == 32);
  std::size_t at = taken;
  while (at < lots.size()) {
    at += parser.feed(std::span(lots).subspan(at));
    while (parser.next(r)) ++replies;
  }
  CHECK(replies == 100);
  check_accounting(parser);
}

TEST_CASE("random ASCII garbage and a line end leave the parser in step", "[sdh2][parser]") {
  for (unsigned seed = 1; seed <= 100; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> byte(0, 127);
    Bytes garbage(static_cast<std::size_t>(1 + seed * 7 % 600));
    for (auto& b : garbage) b = static_cast<std::uint8_t>(byte(rng));
    ReplyParser parser;
    INFO("seed " << seed);
    parse_whole(parser, garbage + ascii("\n"));
    REQUIRE(parse(parser, kSession, {5, 1, 30}) == kSessionReplies);
    check_accounting(parser);
  }
}

TEST_CASE("random binary garbage and a discard leave the parser in step", "[sdh2][parser]") {
  for (unsigned seed = 1; seed <= 100; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> byte(0, 255);
    Bytes garbage(static_cast<std::size_t>(1 + seed * 7 % 300));
    for (auto& b : garbage) b = static_cast<std::uint8_t>(byte(rng));
    ReplyParser parser;
    INFO("seed " << seed);
    // Whatever the garbage did, a resync (discard) or a line end plus a binary message gets back in step.
    parse_whole(parser, garbage);
    parser.discard_pending();
    REQUIRE(parse(parser, kSession, {13}) == kSessionReplies);
    check_accounting(parser);
  }
}
