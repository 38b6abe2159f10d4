// SPDX-License-Identifier: Apache-2.0
// The byte stream ↔ CAN frames rule, without a bus.
#include "sdh/link/can_stream.hpp"

#include <catch2/catch.hpp>

#include <random>
#include <vector>

using namespace sdh::link;

TEST_CASE("31 bytes leave as frames of 8, 8, 8 and 7 bytes on the write ID", "[can_stream]") {
  ByteQueue<64> pending;
  std::vector<std::uint8_t> message(31);
  for (std::size_t i = 0; i < message.size(); ++i) message[i] = static_cast<std::uint8_t>(i);
  pending.push(message);
  std::vector<int> lengths;
  std::vector<std::uint8_t> carried;
  while (!pending.empty()) {
    const CanFrame f = next_stream_frame(pending, 0x02A);
    CHECK(f.id == 0x02A);
    lengths.push_back(f.length);
    carried.insert(carried.end(), f.data.begin(), f.data.begin() + f.length);
    pending.drop(f.length);
  }
  CHECK(lengths == std::vector<int>{8, 8, 8, 7});
  CHECK(carried == message);
}

TEST_CASE("a frame that was not sent stays queued", "[can_stream]") {
  ByteQueue<64> pending;
  const std::array<std::uint8_t, 3> bytes{1, 2, 3};
  pending.push(bytes);
  const CanFrame first = next_stream_frame(pending, 0x02A);
  const CanFrame again = next_stream_frame(pending, 0x02A);  // the send failed: nothing dropped
  CHECK(first.length == 3);
  CHECK(again.data == first.data);
  CHECK(pending.size() == 3);
}

TEST_CASE("frames of any length reassemble into the original bytes", "[can_stream]") {
  std::mt19937 rng(9);
  std::uniform_int_distribution<int> length(0, 8), value(0, 255);
  ByteQueue<4096> received;
  std::vector<std::uint8_t> sent;
  for (int n = 0; n < 300; ++n) {
    CanFrame f;
    f.length = static_cast<std::uint8_t>(length(rng));
    for (int i = 0; i < f.length; ++i) f.data[i] = static_cast<std::uint8_t>(value(rng));
    sent.insert(sent.end(), f.data.begin(), f.data.begin() + f.length);
    REQUIRE(append_stream_frame(received, f) == 0);
  }
  std::vector<std::uint8_t> out(received.size());
  received.pop(out);
  CHECK(out == sent);
}

TEST_CASE("bytes that do not fit are reported lost, and a bad length is cut to 8", "[can_stream]") {
  ByteQueue<8> received;
  CanFrame f;
  f.length = 6;
  CHECK(append_stream_frame(received, f) == 0);
  CHECK(append_stream_frame(received, f) == 4);
  f.length = 200;
  ByteQueue<16> other;
  CHECK(append_stream_frame(other, f) == 0);
  CHECK(other.size() == 8);
}
