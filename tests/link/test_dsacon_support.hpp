// SPDX-License-Identifier: Apache-2.0
#pragma once
// Helpers for the DSACON32m tests: hex byte strings, and feeding a parser in different chunkings.

#include "bytes.hpp"

#include "sdh/link/dsacon_packet.hpp"

#include <cstdint>
#include <random>
#include <span>
#include <string_view>
#include <vector>

namespace dsacon_test {

using sdh::test::Bytes;
using sdh::test::concat;
using sdh::test::hex;

/// A packet the parser delivered, copied out of its buffer.
struct Parsed {
  std::uint8_t command = 0;
  Bytes payload;
  bool operator==(const Parsed&) const = default;
};

enum class Chunking { whole, one_byte, random_splits };

/// Feeds `bytes` to `parser` cut as `chunking` says (random splits of 0 to 40 bytes from `seed`,
/// empty chunks included) and returns the packets in order.
inline std::vector<Parsed> feed(sdh::dsacon::PacketParser& parser, std::span<const std::uint8_t> bytes,
                                Chunking chunking, unsigned seed = 1) {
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
