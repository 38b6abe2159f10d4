// SPDX-License-Identifier: Apache-2.0
// The DSACON32m library never touches the heap once constructed: counted around every call into
// it, through a troubled bring-up and a streaming session, and through the codecs.
#include "allocation_counter.hpp"
#include "test_dsacon_fake.hpp"

#include "sdh/link/dsacon_commands.hpp"

#include <catch2/catch.hpp>

using namespace sdh::dsacon;
using namespace dsacon_test;
using sdh::test::start_counting_allocations;
using sdh::test::stop_counting_allocations;

TEST_CASE("bring-up with pending, lost and corrupted replies, then streaming, allocates nothing",
          "[dsacon][allocations]") {
  Rig rig;
  rig.hand.pending_replies[command_byte(Command::sensor_info)] = 2;
  rig.hand.drop_replies[command_byte(Command::controller_info)] = 1;
  rig.hand.corrupt_replies[command_byte(Command::matrix_info)] = 1;
  rig.hand.before_reply[command_byte(Command::matrix_info)] = hex("aa aa aa 00 d1 03 01 02");
  rig.hand.pushing = true;
  rig.hand.floods = true;
  std::size_t allocations = 0;
  while (rig.now_s < 15.0) {
    rig.hand.tick(rig.now_s);  // the fake allocates freely; only the client is counted
    start_counting_allocations();
    rig.client.poll(rig.now_s, rig.pipe.host());
    allocations += stop_counting_allocations();
    rig.now_s += kTick_s;
  }
  REQUIRE(rig.client.state() == ClientState::streaming);
  CHECK(rig.client.counters().frames > 100);
  CHECK(rig.client.counters().retries >= 2);
  CHECK(rig.client.parser_counters().crc_errors >= 2);  // the corrupted reply and the broken frame header
  CHECK(allocations == 0);
}

TEST_CASE("the parser, the frame codec and the request encoders allocate nothing", "[dsacon][allocations]") {
  // Built before counting: packets, garbage and a frame's worth of texels.
  std::vector<std::uint16_t> texels(kMaxTexels);
  for (std::size_t i = 0; i < texels.size(); ++i) texels[i] = static_cast<std::uint16_t>((i / 5) % 4096);
  Bytes payload(kMaxPayloadBytes);
  Bytes stream;
  for (int k = 0; k < 20; ++k) {
    const std::size_t n =
        encode_frame(static_cast<std::uint32_t>(k), texels, k % 2 ? FrameEncoding::rle : FrameEncoding::raw, payload);
    Bytes packet(packet_size(n));
    REQUIRE(encode_packet(0x00, std::span(payload).first(n), packet) == packet.size());
    stream.insert(stream.end(), packet.begin(), packet.end());
    stream.insert(stream.end(), {0x1b, 0x5b, 0x35, 0x6e, 0xaa, 0xaa, 0xaa, 0x00, 0x40, 0x00});
  }
  PacketParser parser;
  TactileFrame frame;
  const SensorLayout layout;
  Bytes out(kMaxPacketBytes);
  std::size_t good_frames = 0;

  start_counting_allocations();
  for (std::size_t at = 0; at < stream.size(); at += 37) {
    parser.feed(std::span(stream).subspan(at, std::min<std::size_t>(37, stream.size() - at)),
                [&](const Packet& p) { good_frames += decode_frame(p.payload, layout, frame) == FrameError::none; });
  }
  parser.drain([](const Packet&) {});
  const std::size_t rle_bytes = encode_frame(1, texels, FrameEncoding::rle, out);
  const RequestPacket request = request_matrix_info(3);
  const std::optional<RequestPacket> sensitivity = request_set_sensitivity({{}, 1, 0.5f});
  const std::size_t allocations = stop_counting_allocations();

  CHECK(good_frames == 20);
  CHECK(rle_bytes > 0);
  CHECK(request.size == 9);
  CHECK(sensitivity.has_value());
  CHECK(allocations == 0);
}
