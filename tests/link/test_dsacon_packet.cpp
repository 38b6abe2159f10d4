// SPDX-License-Identifier: Apache-2.0
// DSACON32m packet framing: the encoder and the incremental parser, against packets written by
// hand from the protocol reference (CRCs computed independently with python3).
#include "sdh/link/dsacon_packet.hpp"

#include "test_dsacon_support.hpp"

#include <catch2/catch.hpp>

#include <random>

using namespace sdh::dsacon;
using namespace dsacon_test;

namespace {

const Bytes kStopPush = hex("aa aa aa 03 03 00 01 00 00 2f 6a");
const Bytes kControllerInfoRequest = hex("aa aa aa 01 00 00");
const Bytes kMatrixInfoRequest3 = hex("aa aa aa 0b 01 00 03 a8 cb");
const Bytes kAckOk = hex("aa aa aa 03 02 00 00 00 4b b9");
const Bytes kControllerInfo = hex("aa aa aa 01 12 00 00 00 78 56 34 12 21 20 01 c0 20 03 01 40 42 0f 00 2a 3d 3e");
const Bytes kFrame4Raw = hex("aa aa aa 00 0d 00 04 03 02 01 00 0a 00 0b 00 ff 0f 00 00 b0 3c");

const Parsed kStopPushParsed{0x03, hex("01 00 00")};
const Parsed kControllerInfoRequestParsed{0x01, {}};
const Parsed kAckOkParsed{0x03, hex("00 00")};
const Parsed kFrame4RawParsed{0x00, hex("04 03 02 01 00 0a 00 0b 00 ff 0f 00 00")};

constexpr Chunking kChunkings[] = {Chunking::whole, Chunking::one_byte, Chunking::random_splits};

// Every chunking, and random splits with several seeds.
template <class Check>
void for_every_chunking(const Bytes& stream, Check&& check) {
  for (const Chunking chunking : kChunkings) {
    const unsigned seeds = chunking == Chunking::random_splits ? 20 : 1;
    for (unsigned seed = 1; seed <= seeds; ++seed) {
      PacketParser parser;
      const std::vector<Parsed> packets = feed(parser, stream, chunking, seed);
      check(parser, packets);
    }
  }
}

std::size_t wire_bytes(const std::vector<Parsed>& packets) {
  std::size_t total = 0;
  for (const Parsed& p : packets) total += packet_size(p.payload.size());
  return total;
}

}  // namespace

TEST_CASE("encode_packet writes the stop push packet of the reference", "[dsacon][packet]") {
  std::array<std::uint8_t, 32> out{};
  const Bytes payload = hex("01 00 00");
  const std::size_t n = encode_packet(0x03, payload, out);
  CHECK(Bytes(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(n)) == kStopPush);
}

TEST_CASE("encode_packet sends no CRC without a payload", "[dsacon][packet]") {
  std::array<std::uint8_t, 6> out{};
  REQUIRE(encode_packet(0x01, {}, out) == 6);
  CHECK(Bytes(out.begin(), out.end()) == kControllerInfoRequest);
}

TEST_CASE("encode_packet writes a reply with its CRC low byte first", "[dsacon][packet]") {
  std::array<std::uint8_t, 64> out{};
  const Bytes payload = hex("00 00 78 56 34 12 21 20 01 c0 20 03 01 40 42 0f 00 2a");
  const std::size_t n = encode_packet(0x01, payload, out);
  CHECK(Bytes(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(n)) == kControllerInfo);
}

TEST_CASE("encode_packet refuses a too small buffer and an oversized payload", "[dsacon][packet]") {
  std::array<std::uint8_t, 10> small{};
  CHECK(encode_packet(0x03, hex("01 00 00"), small) == 0);  // needs 11
  std::vector<std::uint8_t> big_payload(kMaxPayloadBytes + 1);
  std::vector<std::uint8_t> out(kMaxPacketBytes + 10);
  CHECK(encode_packet(0x00, big_payload, out) == 0);
}

TEST_CASE("the largest payload, a raw full frame of 486 texels, is 977 bytes and encodes", "[dsacon][packet]") {
  CHECK(kMaxPayloadBytes == 4 + 1 + 2 * 486);
  CHECK(kMaxPacketBytes == 985);
  CHECK(kMaxPreambleSearchBytes == 988);
  const std::vector<std::uint8_t> zeros(977);
  std::vector<std::uint8_t> out(kMaxPacketBytes);
  REQUIRE(encode_packet(0x00, zeros, out) == 985);
  CHECK(Bytes(out.begin(), out.begin() + 6) == hex("aa aa aa 00 d1 03"));
  CHECK(out[983] == 0x12);  // python3: CRC 0x2212
  CHECK(out[984] == 0x22);
}

TEST_CASE("each reference packet parses in every chunking", "[dsacon][packet]") {
  const std::vector<std::pair<Bytes, Parsed>> cases{
      {kStopPush, kStopPushParsed},
      {kControllerInfoRequest, kControllerInfoRequestParsed},
      {kMatrixInfoRequest3, Parsed{0x0B, hex("03")}},
      {kAckOk, kAckOkParsed},
      {kControllerInfo, Parsed{0x01, hex("00 00 78 56 34 12 21 20 01 c0 20 03 01 40 42 0f 00 2a")}},
      {kFrame4Raw, kFrame4RawParsed},
  };
  for (const auto& [bytes, expected] : cases) {
    for_every_chunking(bytes, [&](const PacketParser& parser, const std::vector<Parsed>& packets) {
      REQUIRE(packets.size() == 1);
      CHECK(packets[0] == expected);
      CHECK(parser.counters().packets == 1);
      CHECK(parser.counters().garbage_bytes == 0);
      CHECK(parser.buffered() == 0);
    });
  }
}

TEST_CASE("several packets in one feed come out in order", "[dsacon][packet]") {
  const Bytes stream = concat({kStopPush, kAckOk, kControllerInfoRequest, kFrame4Raw, kControllerInfoRequest, kAckOk});
  for_every_chunking(stream, [&](const PacketParser& parser, const std::vector<Parsed>& packets) {
    const std::vector<Parsed> expected{
        kStopPushParsed, kAckOkParsed, kControllerInfoRequestParsed, kFrame4RawParsed, kControllerInfoRequestParsed,
        kAckOkParsed};
    CHECK(packets == expected);
    CHECK(parser.counters().packets == 6);
    CHECK(parser.counters().garbage_bytes == 0);
  });
}

TEST_CASE("garbage before and between packets is skipped and counted", "[dsacon][packet]") {
  // ESC[5n as the controller sends it after power-up, then a lone 0xAA, a pair, and a
  // preamble-like "aa aa 55".
  const Bytes stream = concat({hex("1b 5b 35 6e 1b 5b 35 6e"), kAckOk, hex("00 aa 01 aa aa 02 aa aa 55"), kFrame4Raw,
                               hex("1b 5b 35 6e"), kStopPush});
  for_every_chunking(stream, [&](const PacketParser& parser, const std::vector<Parsed>& packets) {
    const std::vector<Parsed> expected{kAckOkParsed, kFrame4RawParsed, kStopPushParsed};
    CHECK(packets == expected);
    CHECK(parser.counters().garbage_bytes == 8 + 9 + 4);
    CHECK(parser.counters().crc_errors == 0);
  });
}

TEST_CASE("extra 0xAA bytes before a preamble do not hide the packet", "[dsacon][packet]") {
  const Bytes stream = concat({hex("aa aa"), kAckOk, hex("aa"), kStopPush});
  for_every_chunking(stream, [&](const PacketParser& parser, const std::vector<Parsed>& packets) {
    const std::vector<Parsed> expected{kAckOkParsed, kStopPushParsed};
    CHECK(packets == expected);
    CHECK(parser.counters().garbage_bytes == 3);
  });
}

TEST_CASE("a bad CRC is counted and the next packet parses", "[dsacon][packet]") {
  Bytes bad_crc = kAckOk;
  bad_crc.back() ^= 0x01;
  Bytes bad_payload = kControllerInfo;
  bad_payload[10] ^= 0x40;  // one bit of the serial number
  const Bytes stream = concat({bad_crc, kStopPush, bad_payload, kAckOk});
  for_every_chunking(stream, [&](const PacketParser& parser, const std::vector<Parsed>& packets) {
    const std::vector<Parsed> expected{kStopPushParsed, kAckOkParsed};
    CHECK(packets == expected);
    CHECK(parser.counters().crc_errors == 2);
    CHECK(parser.counters().garbage_bytes == bad_crc.size() + bad_payload.size());
  });
}

TEST_CASE("a length beyond the largest frame is a bad length and the next packet parses", "[dsacon][packet]") {
  // 978 = d2 03: one more than a raw full frame; ff ff: the largest u16.
  const Bytes stream = concat({hex("aa aa aa 00 d2 03"), kAckOk, hex("aa aa aa 01 ff ff 00 00"), kFrame4Raw});
  for_every_chunking(stream, [&](const PacketParser& parser, const std::vector<Parsed>& packets) {
    const std::vector<Parsed> expected{kAckOkParsed, kFrame4RawParsed};
    CHECK(packets == expected);
    CHECK(parser.counters().bad_lengths == 2);
    CHECK(parser.counters().garbage_bytes == 6 + 8);
  });
}

TEST_CASE("a packet hidden inside a failed candidate is still found", "[dsacon][packet]") {
  // The candidate claims 10 payload bytes: the next packet's first bytes. Its CRC fails, and the
  // search resumes one byte after the candidate's start, inside it.
  const Bytes stream = concat({hex("aa aa aa 00 0a 00"), kAckOk, kStopPush});
  for_every_chunking(stream, [&](const PacketParser& parser, const std::vector<Parsed>& packets) {
    const std::vector<Parsed> expected{kAckOkParsed, kStopPushParsed};
    CHECK(packets == expected);
    CHECK(parser.counters().crc_errors == 1);
    CHECK(parser.counters().garbage_bytes == 6);
  });
}

TEST_CASE("a truncated packet costs one CRC error and the next packet parses", "[dsacon][packet]") {
  // The controller info reply breaks off after 10 bytes; the ack that follows is swallowed by its
  // declared length, then found on resynchronisation.
  const Bytes truncated(kControllerInfo.begin(), kControllerInfo.begin() + 10);
  const Bytes stream = concat({truncated, kAckOk, kStopPush, kAckOk});
  for_every_chunking(stream, [&](const PacketParser& parser, const std::vector<Parsed>& packets) {
    const std::vector<Parsed> expected{kAckOkParsed, kStopPushParsed, kAckOkParsed};
    CHECK(packets == expected);
    CHECK(parser.counters().crc_errors == 1);
    CHECK(parser.counters().garbage_bytes == 10);
  });
}

TEST_CASE("a packet longer than its declared length leaves its tail as garbage", "[dsacon][packet]") {
  // Declares 2 payload bytes but carries 3: the CRC is checked over the wrong bytes.
  const Bytes stream = concat({hex("aa aa aa 03 02 00 01 00 00 2f 6a"), kAckOk});
  for_every_chunking(stream, [&](const PacketParser& parser, const std::vector<Parsed>& packets) {
    const std::vector<Parsed> expected{kAckOkParsed};
    CHECK(packets == expected);
    CHECK(parser.counters().crc_errors == 1);
    CHECK(parser.counters().garbage_bytes == 11);
  });
}

TEST_CASE("drain gives up a candidate whose length never came and finds the packet behind it", "[dsacon][packet]") {
  // Claims 0x150 = 336 bytes; only the ack follows, then the line goes quiet.
  const Bytes stream = concat({hex("aa aa aa 00 50 01"), kAckOk});
  for_every_chunking(stream, [&](PacketParser& parser, const std::vector<Parsed>& packets) {
    CHECK(packets.empty());
    CHECK(parser.buffered() == stream.size());
    std::vector<Parsed> drained;
    parser.drain([&](const Packet& p) {
      drained.push_back(Parsed{p.command, Bytes(p.payload.begin(), p.payload.end())});
    });
    const std::vector<Parsed> expected{kAckOkParsed};
    CHECK(drained == expected);
    CHECK(parser.counters().truncated == 1);
    CHECK(parser.counters().garbage_bytes == 6);
    CHECK(parser.buffered() == 0);
  });
}

TEST_CASE("drain counts an unfinished packet at the end as truncated", "[dsacon][packet]") {
  PacketParser parser;
  const Bytes stream = concat({kAckOk, Bytes(kStopPush.begin(), kStopPush.begin() + 7)});
  CHECK(feed(parser, stream, Chunking::whole).size() == 1);
  parser.drain([](const Packet&) { FAIL("nothing complete is left"); });
  CHECK(parser.counters().truncated == 1);
  CHECK(parser.counters().garbage_bytes == 7);
  CHECK(parser.buffered() == 0);
}

TEST_CASE("an unfinished preamble is kept until the next byte decides", "[dsacon][packet]") {
  PacketParser parser;
  CHECK(feed(parser, hex("12 34 aa aa aa aa"), Chunking::whole).empty());
  CHECK(parser.buffered() == 3);
  CHECK(parser.counters().garbage_bytes == 3);
  // ... and a drain drops a bare preamble as garbage, not as a truncated packet.
  parser.drain([](const Packet&) {});
  CHECK(parser.counters().truncated == 0);
  CHECK(parser.counters().garbage_bytes == 6);
}

TEST_CASE("zero-length packets carry no CRC and parse back to back", "[dsacon][packet]") {
  const Bytes stream = concat({kControllerInfoRequest, hex("aa aa aa 02 00 00"), kControllerInfoRequest});
  for_every_chunking(stream, [&](const PacketParser& parser, const std::vector<Parsed>& packets) {
    const std::vector<Parsed> expected{kControllerInfoRequestParsed, Parsed{0x02, {}}, kControllerInfoRequestParsed};
    CHECK(packets == expected);
    CHECK(parser.counters().garbage_bytes == 0);
  });
}

TEST_CASE("a raw full frame of the largest size parses, hand-built bytes", "[dsacon][packet]") {
  // Timestamp 0xCAFEF00D, flags 0, texel i = i for i < 486; python3 gives CRC 0xF36E.
  Bytes stream = hex("aa aa aa 00 d1 03 0d f0 fe ca 00");
  for (unsigned i = 0; i < 486; ++i) {
    stream.push_back(static_cast<std::uint8_t>(i & 0xFF));
    stream.push_back(static_cast<std::uint8_t>(i >> 8));
  }
  stream.push_back(0x6e);
  stream.push_back(0xf3);
  const Bytes two = concat({stream, kAckOk, stream});
  for_every_chunking(two, [&](const PacketParser& parser, const std::vector<Parsed>& packets) {
    REQUIRE(packets.size() == 3);
    CHECK(packets[0].command == 0x00);
    CHECK(packets[0].payload.size() == 977);
    CHECK(packets[0].payload == Bytes(stream.begin() + 6, stream.end() - 2));
    CHECK(packets[1] == kAckOkParsed);
    CHECK(packets[2] == packets[0]);
    CHECK(parser.counters().garbage_bytes == 0);
  });
}

TEST_CASE("a long run without a preamble counts where the library gives up", "[dsacon][packet]") {
  PacketParser parser;
  const Bytes garbage(988, 0x55);
  feed(parser, garbage, Chunking::random_splits, 7);
  CHECK(parser.counters().preamble_search_failures == 1);
  feed(parser, Bytes(987, 0x55), Chunking::whole);
  CHECK(parser.counters().preamble_search_failures == 1);
  // A packet resets the run.
  feed(parser, kAckOk, Chunking::whole);
  feed(parser, Bytes(987, 0x55), Chunking::whole);
  CHECK(parser.counters().preamble_search_failures == 1);
  feed(parser, Bytes(1, 0x55), Chunking::whole);
  CHECK(parser.counters().preamble_search_failures == 2);
  CHECK(parser.counters().garbage_bytes == 988 + 987 + 987 + 1);
}

TEST_CASE("push takes only what fits and feed takes everything", "[dsacon][packet]") {
  PacketParser parser;
  const Bytes lots(3000, 0x00);
  CHECK(parser.push(lots) == kMaxPacketBytes);
  CHECK_FALSE(parser.next().has_value());
  CHECK(parser.buffered() == 0);
  CHECK(parser.push(lots) == kMaxPacketBytes);
}

TEST_CASE("reset drops a partial packet, counted as garbage", "[dsacon][packet]") {
  PacketParser parser;
  feed(parser, Bytes(kControllerInfo.begin(), kControllerInfo.begin() + 12), Chunking::whole);
  CHECK(parser.buffered() == 12);
  parser.reset();
  CHECK(parser.buffered() == 0);
  CHECK(parser.counters().garbage_bytes == 12);
  // The rest of that packet is now garbage, and the next packet parses.
  const std::vector<Parsed> packets =
      feed(parser, concat({Bytes(kControllerInfo.begin() + 12, kControllerInfo.end()), kAckOk}), Chunking::one_byte);
  const std::vector<Parsed> expected{kAckOkParsed};
  CHECK(packets == expected);
}

TEST_CASE("random packets and garbage: every packet comes out and every byte is accounted for", "[dsacon][packet]") {
  for (unsigned seed = 1; seed <= 30; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> byte(0, 255);
    std::uniform_int_distribution<std::size_t> length(0, 60);
    Bytes stream;
    std::vector<Parsed> sent;
    for (int i = 0; i < 40; ++i) {
      // Garbage: bytes other than 0xAA, with at most a pair of 0xAA in a row, so that it never
      // forms a preamble of its own.
      const std::size_t garbage = length(rng) % 8;
      for (std::size_t g = 0; g < garbage; ++g) {
        const auto b = static_cast<std::uint8_t>(byte(rng));
        stream.push_back(b == 0xAA ? 0x00 : b);
        if (g % 3 == 1) stream.insert(stream.end(), {0xAA, 0xAA, 0x01});
      }
      Parsed p{static_cast<std::uint8_t>(byte(rng) % 0x15), Bytes(length(rng))};
      for (auto& b : p.payload) b = static_cast<std::uint8_t>(byte(rng));
      std::vector<std::uint8_t> encoded(packet_size(p.payload.size()));
      REQUIRE(encode_packet(p.command, p.payload, encoded) == encoded.size());
      stream.insert(stream.end(), encoded.begin(), encoded.end());
      sent.push_back(std::move(p));
    }
    for_every_chunking(stream, [&](const PacketParser& parser, const std::vector<Parsed>& packets) {
      CHECK(packets == sent);
      CHECK(parser.counters().crc_errors == 0);
      CHECK(parser.counters().garbage_bytes + wire_bytes(packets) + parser.buffered() == stream.size());
    });
  }
}
