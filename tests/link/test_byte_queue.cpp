// SPDX-License-Identifier: Apache-2.0
// The fixed-capacity byte FIFO under every link.
#include "sdh/link/byte_queue.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cstdint>
#include <vector>

using sdh::link::ByteQueue;

TEST_CASE("bytes come out in the order they went in, across the wrap", "[byte_queue]") {
  ByteQueue<8> q;
  std::uint8_t next_in = 0, next_out = 0;
  for (int round = 0; round < 100; ++round) {
    const std::array<std::uint8_t, 3> chunk{next_in, std::uint8_t(next_in + 1), std::uint8_t(next_in + 2)};
    next_in = std::uint8_t(next_in + q.push(chunk));  // a full queue takes only a prefix
    std::array<std::uint8_t, 2> out{};
    const std::size_t n = q.pop(out);
    for (std::size_t i = 0; i < n; ++i) REQUIRE(out[i] == next_out++);
  }
}

TEST_CASE("a full queue accepts only what fits", "[byte_queue]") {
  ByteQueue<4> q;
  const std::array<std::uint8_t, 6> six{1, 2, 3, 4, 5, 6};
  CHECK(q.push(six) == 4);
  CHECK(q.free_space() == 0);
  CHECK(q.push(six) == 0);
  CHECK(q[0] == 1);
  CHECK(q[3] == 4);
  q.drop(3);
  CHECK(q.size() == 1);
  CHECK(q[0] == 4);
  q.drop(10);
  CHECK(q.empty());
}

TEST_CASE("peek leaves the bytes in place", "[byte_queue]") {
  ByteQueue<16> q;
  const std::array<std::uint8_t, 3> abc{'a', 'b', 'c'};
  q.push(abc);
  std::array<std::uint8_t, 8> out{};
  CHECK(q.peek(out) == 3);
  CHECK(q.size() == 3);
  CHECK(q.pop(std::span(out).first(2)) == 2);
  CHECK(q[0] == 'c');
}
