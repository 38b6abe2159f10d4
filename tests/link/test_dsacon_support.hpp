#pragma once
// Helpers for the DSACON32m tests: hex byte strings, and feeding a parser in different chunkings.

#include "sdh/link/dsacon_packet.hpp"

#include <cstdint>
#include <random>
#include <span>
#include <string_view>
#include <vector>

namespace dsacon_test {

using Bytes = std::vector<std::uint8_t>;

/// "aa aa 03" → {0xAA, 0xAA, 0x03}; whitespace between bytes is ignored.
inline Bytes hex(std::string_view text) {
  Bytes out;
  int high = -1;
  for (const char c : text) {
    int nibble = -1;
    if (c >= '0' && c <= '9') nibble = c - '0';
    if (c >= 'a' && c <= 'f') nibble = c - 'a' + 10;
    if (c >= 'A' && c <= 'F') nibble = c - 'A' + 10;
    if (nibble < 0) continue;
    if (high < 0) {
      high = nibble;
    } else {
      out.push_back(static_cast<std::uint8_t>(high * 16 + nibble));
      high = -1;
    }
  }
  return out;
}

inline Bytes concat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const Bytes& part : parts) out.insert(out.end(), part.begin(), part.end());
  return out;
}

/// A packet the parser delivered, copied out of its buffer.
struct Parsed {
  std::uint8_t command = 0;
  Bytes payload;
  bool operator==(const Parsed&) const = default;
};

enum class Chunking { whole, one_byte, random_splits };

/// Feeds `bytes` to `parser` cut as `chunking` says (random splits of 0 to 40 bytes from `seed`,
/// empty chunks included) and returns the packets in order.
inline std::vector<Parsed> feed(sdh::dsacon::PacketParser& parser, std::span<const std::uint8_t> bytes, Chunking chunking,
                                unsigned seed = 1) {
  std::vector<Parsed> out;
  const auto collect = [&](const sdh::dsacon::Packet& p) {
    out.push_back(Parsed{p.command, Bytes(p.payload.begin(), p.payload.end())});
  };
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::size_t> split(0, 40);
  std::size_t at = 0;
  while (at < bytes.size()) {
    std::size_t n = bytes.size() - at;
    if (chunking == Chunking::one_byte) n = 1;
    if (chunking == Chunking::random_splits) n = std::min(n, split(rng));
    parser.feed(bytes.subspan(at, n), collect);
    at += n;
  }
  return out;
}

inline std::vector<Parsed> feed_new(std::span<const std::uint8_t> bytes, Chunking chunking, unsigned seed = 1) {
  sdh::dsacon::PacketParser parser;
  return feed(parser, bytes, chunking, seed);
}

}  // namespace dsacon_test
