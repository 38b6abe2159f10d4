// SPDX-License-Identifier: Apache-2.0
#pragma once
// DSACON32m packet framing, both directions:
//
//   AA AA AA | command u8 | length u16 LE | payload[length] | crc u16 LE (only when length > 0)
//
// The CRC covers the command, both length bytes and the payload (Schunk's library computes it so,
// and the "stop push mode" packet aa aa aa 03 03 00 01 00 00 2f 6a confirms it). Packets without
// payload carry no CRC, so nothing protects them.

#include "sdh/geometry.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

namespace sdh::dsacon {

constexpr std::uint8_t kPreambleByte = 0xAA;
constexpr std::size_t kPreambleBytes = 3;
constexpr std::size_t kHeaderBytes = kPreambleBytes + 3;  ///< preamble, command, length
constexpr std::size_t kCrcBytes = 2;

/// Texels of the SDH2's six matrices: a proximal 6×14 and a distal 6×13 pad on each finger.
constexpr std::size_t kSdh2Texels = 3 * (kProximalTexels + kDistalTexels);
/// The most texels a frame can hold here: the SDH2's.
constexpr std::size_t kMaxTexels = kSdh2Texels;
/// A frame payload's timestamp (u32) and flags (u8) before the texel data.
constexpr std::size_t kFrameHeaderBytes = 5;
/// The largest payload the controller sends: a raw (not run-length encoded) full frame. RLE never
/// needs more, since each of its units covers at least one texel.
constexpr std::size_t kMaxPayloadBytes = kFrameHeaderBytes + 2 * kMaxTexels;
constexpr std::size_t kMaxPacketBytes = kHeaderBytes + kMaxPayloadBytes + kCrcBytes;
/// The library gives up looking for a preamble after this many bytes: two raw frames' worth of
/// texel bytes, 2·3·(6·(14+13)), plus 16.
constexpr std::size_t kMaxPreambleSearchBytes = 2 * 3 * (6 * (14 + 13)) + 16;

/// Bytes on the wire for a packet with `payload_bytes` of payload.
constexpr std::size_t packet_size(std::size_t payload_bytes) {
  return kHeaderBytes + payload_bytes + (payload_bytes > 0 ? kCrcBytes : 0);
}

/// Writes one packet into the front of `out`; returns its size, or 0 (nothing usable written)
/// when the payload exceeds kMaxPayloadBytes or `out` is too small.
std::size_t encode_packet(std::uint8_t command, std::span<const std::uint8_t> payload, std::span<std::uint8_t> out);

/// One parsed packet. The payload points into the parser's buffer: valid until the parser's next
/// push(), next() or reset().
struct Packet {
  std::uint8_t command = 0;
  std::span<const std::uint8_t> payload;
};

struct ParserCounters {
  std::uint64_t packets = 0;        ///< delivered with a good CRC (or no payload)
  std::uint64_t garbage_bytes = 0;  ///< dropped outside any delivered packet
  std::uint64_t crc_errors = 0;     ///< candidates whose CRC did not match
  std::uint64_t bad_lengths = 0;    ///< candidates whose length exceeded kMaxPayloadBytes
  std::uint64_t truncated = 0;      ///< candidates given up by drain(): their declared length never came
  /// Times kMaxPreambleSearchBytes garbage bytes went by without a packet: where the library
  /// would have given up on the stream.
  std::uint64_t preamble_search_failures = 0;
};

/// Incremental packet parser for a byte stream cut anywhere. A candidate packet starts at the last
/// three bytes of a run of 0xAA (no command id is 0xAA, so a stray 0xAA before a real preamble
/// does not hide it). A candidate that fails its length or CRC check is dropped one byte at a
/// time: the search resumes at its second byte, so a real packet that began inside it is still
/// found. Every byte pushed ends up in exactly one of: a delivered packet, garbage_bytes, or the
/// buffer (buffered()).
///
/// Work per byte is bounded by kMaxPacketBytes (a byte is re-examined once per failed candidate
/// that covers it); memory is a fixed buffer of kMaxPacketBytes. No allocation, no exceptions.
class PacketParser {
 public:
  /// Copies as many of `bytes` as fit into the buffer; returns how many. Once next() has
  /// returned nullopt, at least one byte always fits.
  std::size_t push(std::span<const std::uint8_t> bytes);

  /// The next complete, checked packet in the buffer, or nullopt when more bytes are needed.
  std::optional<Packet> next();

  /// Pushes all of `bytes`, calling `on_packet(const Packet&)` for each packet as it completes.
  template <class OnPacket>
  void feed(std::span<const std::uint8_t> bytes, OnPacket&& on_packet) {
    do {
      bytes = bytes.subspan(push(bytes));
      while (const std::optional<Packet> packet = next()) on_packet(*packet);
    } while (!bytes.empty());
  }

  /// For when the stream has gone quiet (a reply timed out): a candidate whose declared length
  /// has not arrived may be a damaged packet covering a good one. Gives up each incomplete
  /// candidate in the buffer (counted in `truncated`) and delivers every complete packet behind
  /// it, as feed() does, leaving the buffer empty.
  template <class OnPacket>
  void drain(OnPacket&& on_packet) {
    do {
      while (const std::optional<Packet> packet = next()) on_packet(*packet);
    } while (abandon_front());
  }

  /// Drops whatever is buffered (counted as garbage), e.g. after the caller flushed the line.
  void reset();

  const ParserCounters& counters() const { return counters_; }
  /// Bytes held back as the possible start of a packet.
  std::size_t buffered() const { return end_ - begin_; }

 private:
  void drop_garbage(std::size_t bytes);
  /// Drops the first byte of what next() left in the buffer; false when it was empty.
  bool abandon_front();

  std::array<std::uint8_t, kMaxPacketBytes> buffer_{};
  std::size_t begin_ = 0;              ///< first byte not yet consumed
  std::size_t end_ = 0;                ///< one past the last byte pushed
  std::size_t garbage_run_bytes_ = 0;  ///< garbage since the last packet, towards preamble_search_failures
  ParserCounters counters_{};
};

}  // namespace sdh::dsacon
