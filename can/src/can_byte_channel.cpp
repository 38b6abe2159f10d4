// SPDX-License-Identifier: Apache-2.0
#include "sdh/link/can_byte_channel.hpp"

#include "sdh/link/can_stream.hpp"

#include <array>

namespace sdh::link {

CanByteChannel::Opened CanByteChannel::open(const std::string& interface, CanStreamIds ids, StreamEnd end,
                                            int frames_per_service) {
  const std::uint32_t send_id = end == StreamEnd::host ? ids.host_to_hand : ids.hand_to_host;
  const std::uint32_t receive_id = end == StreamEnd::host ? ids.hand_to_host : ids.host_to_hand;
  const std::array<std::uint32_t, 1> receive_ids{receive_id};
  CanSocket::Opened opened = CanSocket::open(interface, receive_ids);
  if (!opened.socket) return {std::nullopt, opened.error};
  return {CanByteChannel(std::move(*opened.socket), send_id, frames_per_service), {}};
}

void CanByteChannel::service() {
  std::array<CanFrame, 16> frames;
  for (std::size_t n; (n = socket_.receive(frames)) > 0;) {
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t lost = append_stream_frame(rx_, frames[i]);
      counters_.bytes_received += frames[i].length - lost;
      counters_.receive_overflow_bytes += lost;
    }
    if (n < frames.size()) break;
  }

  for (int sent = 0; sent < frames_per_service_ && !tx_.empty(); ++sent) {
    const CanFrame frame = next_stream_frame(tx_, send_id_);
    // Bytes leave the queue only once the kernel took the frame; a full transmit queue is
    // retried on the next call, never waited on.
    if (socket_.send(frame) != SendResult::sent) break;
    tx_.drop(frame.length);
    counters_.bytes_sent += frame.length;
  }
}

}  // namespace sdh::link
