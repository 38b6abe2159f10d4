// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: arbitrary bytes, cut into chunks chosen by the input, through the DSACON32m
// packet parser, the frame decoder and the host client. Checks that the packets do not depend on
// the chunking, that every pushed byte is accounted for, and that decoded frames re-encode to
// the same texels.
#include "sdh/link/dsacon_client.hpp"
#include "sdh/link/dsacon_crc.hpp"
#include "sdh/link/dsacon_frame.hpp"
#include "sdh/link/dsacon_packet.hpp"
#include "sdh/link/memory_channel.hpp"

#include <cstdint>
#include <cstdlib>
#include <span>
#include <vector>

using namespace sdh::dsacon;

namespace {

void require(bool condition) {
  if (!condition) std::abort();
}

struct Seen {
  std::uint8_t command;
  std::vector<std::uint8_t> payload;
  bool operator==(const Seen&) const = default;
};

// Chunk sizes from a xorshift generator, so that the same input always cuts the same way.
class Chunker {
 public:
  Chunker(std::uint32_t seed, std::size_t max_chunk) : state_(seed | 1u), max_chunk_(max_chunk) {}
  std::size_t next() {
    state_ ^= state_ << 13;
    state_ ^= state_ >> 17;
    state_ ^= state_ << 5;
    return state_ % (max_chunk_ + 1);  // 0 included: empty feeds must be harmless
  }

 private:
  std::uint32_t state_;
  std::size_t max_chunk_;
};

struct Run {
  std::vector<Seen> packets;
  ParserCounters counters;
};

Run parse(std::span<const std::uint8_t> stream, Chunker* chunker) {
  PacketParser parser;
  Run run;
  std::size_t pushed = 0;
  std::size_t packet_bytes = 0;
  const auto on_packet = [&](const Packet& p) {
    require(p.payload.size() <= kMaxPayloadBytes);
    packet_bytes += packet_size(p.payload.size());
    run.packets.push_back(Seen{p.command, {p.payload.begin(), p.payload.end()}});
  };
  std::size_t at = 0;
  while (at < stream.size()) {
    const std::size_t n = chunker ? std::min(chunker->next(), stream.size() - at) : stream.size() - at;
    parser.feed(stream.subspan(at, n), on_packet);
    at += n;
    pushed += n;
    require(parser.buffered() < kMaxPacketBytes);
    require(parser.counters().garbage_bytes + packet_bytes + parser.buffered() == pushed);
    require(parser.counters().packets == run.packets.size());
  }
  parser.drain(on_packet);
  require(parser.buffered() == 0);
  require(parser.counters().garbage_bytes + packet_bytes == pushed);
  run.counters = parser.counters();
  return run;
}

void check_frame(std::span<const std::uint8_t> payload, const SensorLayout& layout) {
  TactileFrame frame;
  if (decode_frame(payload, layout, frame) != FrameError::none) return;
  const std::span<const std::uint16_t> texels(frame.texels.data(), layout.texel_count());
  for (const std::uint16_t t : texels)
    if (t > kMaxFrameTexelValue) return;  // raw frames carry 16 bits; the encoder takes 12
  for (const FrameEncoding encoding : {FrameEncoding::raw, FrameEncoding::rle}) {
    std::vector<std::uint8_t> encoded(kMaxPayloadBytes);
    const std::size_t n = encode_frame(frame.timestamp_ms, texels, encoding, encoded);
    require(n > 0 && n == encoded_frame_size(texels, encoding));
    TactileFrame again;
    require(decode_frame(std::span(encoded).first(n), layout, again) == FrameError::none);
    require(again.timestamp_ms == frame.timestamp_ms);
    for (std::size_t i = 0; i < texels.size(); ++i) require(again.texels[i] == texels[i]);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 5) return 0;
  // Byte 0 picks the largest chunk, bytes 1-4 seed the cuts, the rest is the stream.
  constexpr std::size_t kMaxChunks[] = {1, 3, 16, 64, 300, 1200};
  const std::size_t max_chunk = kMaxChunks[data[0] % std::size(kMaxChunks)];
  const std::uint32_t seed = static_cast<std::uint32_t>(data[1]) | (static_cast<std::uint32_t>(data[2]) << 8) |
                             (static_cast<std::uint32_t>(data[3]) << 16) | (static_cast<std::uint32_t>(data[4]) << 24);
  const std::span<const std::uint8_t> stream(data + 5, size - 5);

  const Run whole = parse(stream, nullptr);
  Chunker chunker(seed, max_chunk);
  const Run chunked = parse(stream, &chunker);
  require(whole.packets == chunked.packets);
  require(whole.counters.crc_errors == chunked.counters.crc_errors);
  require(whole.counters.bad_lengths == chunked.counters.bad_lengths);
  require(whole.counters.garbage_bytes == chunked.counters.garbage_bytes);

  // A small layout from the seed, besides the SDH2's, so that short inputs decode too.
  SensorLayout small;
  const MatrixSize sizes[2] = {
      {static_cast<std::uint16_t>(1 + data[1] % 6), static_cast<std::uint16_t>(1 + data[2] % 6)},
      {static_cast<std::uint16_t>(1 + data[3] % 4), 1}};
  require(small.assign(sizes));
  const SensorLayout sdh2;
  for (const Seen& p : whole.packets) {
    // Whatever was delivered re-encodes to a packet that parses back the same.
    std::vector<std::uint8_t> wire(packet_size(p.payload.size()));
    require(encode_packet(p.command, p.payload, wire) == wire.size());
    require(parse(wire, nullptr).packets == std::vector<Seen>{p});
    check_frame(p.payload, sdh2);
    check_frame(p.payload, small);
  }
  check_frame(stream, sdh2);
  check_frame(stream, small);

  // The client over the same bytes: whatever it makes of them, it must not misbehave.
  sdh::link::MemoryPipe pipe;
  Client client;
  double now_s = 0.0;
  std::size_t at = 0;
  Chunker client_chunks(seed ^ 0x9E3779B9u, max_chunk);
  while (at < stream.size()) {
    const std::size_t n = std::min(client_chunks.next(), stream.size() - at);
    at += pipe.hand().send(stream.subspan(at, n));
    client.poll(now_s, pipe.host());
    std::uint8_t sink[256];
    while (pipe.hand().receive(sink) > 0) {
    }
    now_s += 0.05;
  }
  require(client.latest_frame() == nullptr || client.state() == ClientState::streaming);
  return 0;
}
