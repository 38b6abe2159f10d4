// SPDX-License-Identifier: Apache-2.0
#pragma once
// How a byte stream maps onto CAN frames and back: the SDH2's rule, kept apart from the socket
// so that it can be tested and fuzzed without a bus.

#include "sdh/link/byte_queue.hpp"
#include "sdh/link/can_socket.hpp"

#include <cstdint>

namespace sdh::link {

/// The next frame to send: up to 8 bytes from the front of `pending`, left in the queue until
/// the frame has really gone (the caller drops `frame.length` bytes then).
template <std::size_t N>
CanFrame next_stream_frame(const ByteQueue<N>& pending, std::uint32_t id) {
  CanFrame frame;
  frame.id = id;
  frame.length = static_cast<std::uint8_t>(pending.peek(frame.data));
  return frame;
}

/// Appends a received frame's bytes to `received`; returns how many did not fit (lost).
template <std::size_t N>
std::size_t append_stream_frame(ByteQueue<N>& received, const CanFrame& frame) {
  const std::uint8_t length = frame.length <= 8 ? frame.length : 8;
  return length - received.push(std::span(frame.data).first(length));
}

}  // namespace sdh::link
