// SPDX-License-Identifier: Apache-2.0
// The SDH2's binary messages on RS-232: the CRC16 against a checksum worked out by hand from its
// definition, the table against the bit-by-bit definition, and the encoders and both parsers with
// the CRC on (good, bad, in every chunking) and off (CAN and TCP, unchanged).
#include "sdh/link/sdh2_binary.hpp"
#include "sdh/link/sdh2_crc.hpp"
#include "sdh/link/sdh2_encode.hpp"
#include "sdh/link/sdh2_hand_encode.hpp"
#include "sdh/link/sdh2_hand_parser.hpp"
#include "sdh/link/sdh2_parser.hpp"

#include "bytes.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cstdint>
#include <random>
#include <vector>

using namespace sdh::sdh2;
using namespace sdh::test;

namespace {

// A `pos` read on RS-232: code 0x83, nb_data_bytes 3 (nb_valid and the CRC), nb_valid 0, then
// the CRC low byte first. Worked out by hand below.
const Bytes kPosReadCrc = hex("83 03 00 dc 1e");
// The `pos` reply of the protocol reference with its CRC: nb_data_bytes 0x20 = 32.
const Bytes kPosReplyCrc = hex("83 20 07 00 00000000 000020c1 00002041 000020c1 00002041 000020c1 00002041 4e 5a");
const Bytes kPosReplyPlain = hex("83 1e 07 00 00000000 000020c1 00002041 000020c1 00002041 000020c1 00002041");
// The reference's worked example p = [0, -10, 10, -10, 10, -10, 10] with its CRC: 33 bytes.
const Bytes kPWriteCrc = hex("85 1f 07 00000000 000020c1 00002041 000020c1 00002041 000020c1 00002041 c5 00");
const std::array<double, 7> kWorkedExample{0, -10, 10, -10, 10, -10, 10};

std::vector<Reply> replies(ReplyParser& parser, const Bytes& stream, std::size_t chunk) {
  std::vector<Reply> out;
  Reply reply;
  for (std::size_t at = 0; at < stream.size();) {
    at += parser.feed(std::span(stream).subspan(at, std::min(chunk, stream.size() - at)));
    while (parser.next(reply)) out.push_back(reply);
  }
  return out;
}

std::vector<ReceivedRequest> requests(RequestParser& parser, const Bytes& stream, std::size_t chunk) {
  std::vector<ReceivedRequest> out;
  ReceivedRequest request;
  for (std::size_t at = 0; at < stream.size();) {
    at += parser.feed(std::span(stream).subspan(at, std::min(chunk, stream.size() - at)));
    while (parser.next(request)) out.push_back(request);
  }
  return out;
}

Bytes flipped(Bytes bytes, std::size_t at, std::uint8_t mask) {
  bytes.at(at) ^= mask;
  return bytes;
}

}  // namespace

TEST_CASE("the CRC16 of a pos read, worked out by hand from the definition", "[sdh2][crc]") {
  // The update is crc' = (crc >> 8) ^ T[(crc ^ byte) & 0xFF], with T[i] = i·x^16 mod
  // x^16 + x^12 + x^5 + 1 shifting MSB-first, from crc = 0xFFFF. T is linear in i, so
  // T[i] is the XOR of its bits' entries: T[0x01] = 0x1021, and each next bit shifts left once,
  // XORing 0x1021 in when bit 15 falls out: T[0x02] = 0x2042, T[0x04] = 0x4084, T[0x08] = 0x8108,
  // T[0x10] = 0x0210 ^ 0x1021 = 0x1231, T[0x20] = 0x2462, T[0x40] = 0x48C4, T[0x80] = 0x9188.
  //   0x83: index 0xFF ^ 0x83 = 0x7C; T[0x7C] = 48C4^2462^1231^8108^4084 = 0xBF1B;
  //         crc = 0x00FF ^ 0xBF1B = 0xBFE4
  //   0x03: index 0xE4 ^ 0x03 = 0xE7; T[0xE7] = 9188^48C4^2462^4084^2042^1021 = 0x8DC9;
  //         crc = 0x00BF ^ 0x8DC9 = 0x8D76
  //   0x00: index 0x76; T[0x76] = 48C4^2462^1231^4084^2042 = 0x1E51; crc = 0x008D ^ 0x1E51 = 0x1EDC
  const Bytes message = hex("83 03 00");
  CHECK(crc16(message) == 0x1EDC);
  CHECK(crc16_bitwise(message) == 0x1EDC);
  // The DSACON32m's check value: Schunk's library uses the one CRC for both controllers.
  CHECK(crc16(ascii("123456789")) == 0x6EB4);
  // Continuing from a partial checksum is the same as one pass.
  CHECK(crc16(hex("00"), crc16(hex("83 03"))) == 0x1EDC);
}

TEST_CASE("the table-driven CRC16 agrees with the bit-by-bit definition", "[sdh2][crc]") {
  std::mt19937 random(12);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> length(0, 40);
  for (int i = 0; i < 2000; ++i) {
    Bytes message(static_cast<std::size_t>(length(random)));
    for (auto& b : message) b = static_cast<std::uint8_t>(byte(random));
    const auto start = static_cast<std::uint16_t>(i % 3 == 0 ? kCrcInitial : byte(random) * 257);
    REQUIRE(crc16(message, start) == crc16_bitwise(message, start));
  }
  // Every single byte from every starting low byte: the whole table.
  for (unsigned b = 0; b < 256; ++b) {
    const std::array<std::uint8_t, 1> one{static_cast<std::uint8_t>(b)};
    REQUIRE(crc16(one, 0x1200) == crc16_bitwise(one, 0x1200));
  }
}

TEST_CASE("binary requests and responses on RS-232 carry the CRC, counted in nb_data_bytes", "[sdh2][crc]") {
  std::array<std::uint8_t, 64> out{};
  REQUIRE(encode_binary_read(out, Command::pos, BinaryCrc::crc16) == 5);
  CHECK(Bytes(out.begin(), out.begin() + 5) == kPosReadCrc);
  REQUIRE(encode_binary_write(out, Command::p, kWorkedExample, BinaryCrc::crc16) == 33);
  CHECK(Bytes(out.begin(), out.begin() + 33) == kPWriteCrc);
  const std::array<double, 7> angles{0, -10, 10, -10, 10, -10, 10};
  REQUIRE(encode_binary_response(out, Command::pos, ReturnCode::ok, angles, BinaryCrc::crc16) == 34);
  CHECK(Bytes(out.begin(), out.begin() + 34) == kPosReplyCrc);
  // No room for the CRC: nothing written.
  CHECK(encode_binary_read(std::span(out).first(4), Command::pos, BinaryCrc::crc16) == 0);
  CHECK(encode_binary_response(std::span(out).first(33), Command::pos, ReturnCode::ok, angles, BinaryCrc::crc16) == 0);
  // Without it (CAN, TCP) as before.
  CHECK(encode_binary_read(out, Command::pos) == 3);
  CHECK(encode_binary_response(out, Command::pos, ReturnCode::ok, angles) == 32);
  CHECK(Bytes(out.begin(), out.begin() + 32) == kPosReplyPlain);
}

TEST_CASE("a reply with a good CRC parses in any chunking, its CRC not taken for values", "[sdh2][crc]") {
  for (const std::size_t chunk : {1u, 2u, 3u, 8u, 33u, 34u, 100u}) {
    INFO("chunks of " << chunk);
    ReplyParser parser(BinaryCrc::crc16);
    const auto got = replies(parser, concat({kPosReplyCrc, ascii("VER=0.0.3.1\r\n"), kPosReplyCrc}), chunk);
    REQUIRE(got.size() == 3);
    CHECK(got[0].kind == ReplyKind::binary);
    CHECK(got[0].command == Command::pos);
    CHECK(got[0].value_count == 7);
    CHECK(got[0].values[1] == -10.0);
    CHECK(got[0].values[6] == 10.0);
    CHECK(got[1].kind == ReplyKind::ascii);
    CHECK(got[2].values[2] == 10.0);
    CHECK(parser.counters().binary_replies == 2);
    CHECK(parser.counters().crc_errors == 0);
    CHECK(parser.pending_bytes() == 0);
  }
}

TEST_CASE("a reply with a bad CRC is counted and never believed, and the next good one parses", "[sdh2][crc]") {
  // A value's bit flipped, the CRC's own bytes flipped, the status flipped to another valid code.
  const std::vector<Bytes> bad{flipped(kPosReplyCrc, 9, 0x01), flipped(kPosReplyCrc, 32, 0xFF),
                               flipped(kPosReplyCrc, 33, 0x10), flipped(kPosReplyCrc, 3, 0x18)};
  for (const Bytes& message : bad) {
    for (const std::size_t chunk : {1u, 5u, 34u}) {
      ReplyParser parser(BinaryCrc::crc16);
      const auto got = replies(parser, message + kPosReplyCrc, chunk);
      REQUIRE(got.size() == 1);
      CHECK(got[0].values[1] == -10.0);
      const ReplyCounters c = parser.counters();
      CHECK(c.crc_errors == 1);
      CHECK(c.binary_replies == 1);
      CHECK(c.frames.binary_messages == 2);
      CHECK(c.frames.bad_crcs == 1);
      CHECK(c.frames.last_bad_crc_carried == carried_crc(message));
      CHECK(c.frames.last_bad_crc_computed == crc16(std::span(message).first(32)));
      CHECK(c.frames.last_bad_crc_carried != c.frames.last_bad_crc_computed);
    }
  }
}

TEST_CASE("a reply cut short waits for its CRC, and one without a CRC is no reply on RS-232", "[sdh2][crc]") {
  ReplyParser parser(BinaryCrc::crc16);
  // All but the CRC's last byte: nothing yet.
  CHECK(replies(parser, Bytes(kPosReplyCrc.begin(), kPosReplyCrc.end() - 1), 7).empty());
  CHECK(parser.pending_bytes() == 33);
  Reply reply;
  parser.feed(std::span(kPosReplyCrc).last(1));
  REQUIRE(parser.next(reply));
  CHECK(reply.values[6] == 10.0);
  // A CAN/TCP reply (nb_data_bytes 30) cannot be a message with a CRC: its header is refused.
  ReplyParser strict(BinaryCrc::crc16);
  CHECK(replies(strict, kPosReplyPlain + kPosReplyCrc, 1).size() == 1);
  CHECK(strict.counters().frames.bad_binary_headers >= 1);
  CHECK(strict.counters().crc_errors == 0);
}

TEST_CASE("on CAN and TCP binary messages carry no CRC, as before", "[sdh2][crc]") {
  ReplyParser parser;  // BinaryCrc::none
  const auto got = replies(parser, kPosReplyPlain + kPosReplyPlain, 5);
  REQUIRE(got.size() == 2);
  CHECK(got[1].values[1] == -10.0);
  CHECK(parser.counters().crc_errors == 0);
  // An RS-232 reply's length (nb_data_bytes 32) is no CRC-less message's.
  ReplyParser plain;
  CHECK(replies(plain, kPosReplyCrc, 34).empty());
  CHECK(plain.counters().frames.bad_binary_headers >= 1);
  CHECK(plain.counters().frames.bad_crcs == 0);
  RequestParser hand;
  const auto got_requests = requests(hand, hex("83 01 00"), 1);
  REQUIRE(got_requests.size() == 1);
  CHECK(got_requests[0].error == ReturnCode::ok);
}

TEST_CASE("the hand takes requests with a good CRC and refuses a bad one with crc_error", "[sdh2][crc]") {
  for (const std::size_t chunk : {1u, 4u, 40u}) {
    RequestParser parser(BinaryCrc::crc16);
    const auto got =
        requests(parser, concat({kPosReadCrc, kPWriteCrc, flipped(kPWriteCrc, 10, 0x40), ascii("ver\r\n")}), chunk);
    REQUIRE(got.size() == 4);
    CHECK(got[0].command == Command::pos);
    CHECK(got[0].error == ReturnCode::ok);
    CHECK(got[0].value_count == 0);
    CHECK(got[1].command == Command::p);
    CHECK(got[1].value_count == 7);
    CHECK(got[1].values[1] == -10.0);
    // The damaged write: which command its first byte names, refused, no values taken.
    CHECK(got[2].encoding == Encoding::binary);
    CHECK(got[2].command == Command::p);
    CHECK(got[2].error == ReturnCode::crc_error);
    CHECK(got[2].value_count == 0);
    CHECK(got[3].command == Command::ver);
    const RequestCounters c = parser.counters();
    CHECK(c.crc_errors == 1);
    CHECK(c.binary_requests == 3);
    CHECK(c.frames.bad_crcs == 1);
  }
}

TEST_CASE("append_crc adds the CRC to a CRC-less message and refuses what cannot take one", "[sdh2][crc]") {
  std::array<std::uint8_t, 8> out{0x83, 0x01, 0x00};
  REQUIRE(append_crc(out, 3) == 5);
  CHECK(Bytes(out.begin(), out.begin() + 5) == kPosReadCrc);
  CHECK(crc_matches(std::span(out).first(5)));
  CHECK_FALSE(crc_matches(flipped(kPosReadCrc, 2, 0x01)));
  std::array<std::uint8_t, 4> small{0x83, 0x01, 0x00};
  CHECK(append_crc(small, 3) == 0);
  CHECK(append_crc(out, 2) == 0);
}
