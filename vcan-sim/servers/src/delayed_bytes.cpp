// SPDX-License-Identifier: Apache-2.0
#include "sdh/sim/delayed_bytes.hpp"

#include <algorithm>

namespace sdh::sim {

bool DelayedBytes::push(std::span<const std::uint8_t> bytes, double due_s) {
  if (bytes.empty()) return true;
  if (message_count_ == kMaxMessages || bytes.size() > bytes_.free_space()) return false;
  bytes_.push(bytes);
  messages_[(first_message_ + message_count_) % kMaxMessages] = Message{due_s, bytes.size()};
  ++message_count_;
  return true;
}

void DelayedBytes::release(double now_s, link::ByteChannel& channel) {
  std::array<std::uint8_t, 256> chunk{};
  while (message_count_ > 0) {
    Message& message = messages_[first_message_];
    if (message.due_s > now_s) return;
    while (message.remaining > 0) {
      const std::size_t n = bytes_.peek(std::span(chunk).first(std::min(chunk.size(), message.remaining)));
      const std::size_t taken = channel.send(std::span(chunk).first(n));
      bytes_.drop(taken);
      message.remaining -= taken;
      if (taken < n) return;  // the channel is full: the rest goes on a later release
    }
    first_message_ = (first_message_ + 1) % kMaxMessages;
    --message_count_;
  }
}

void DelayedBytes::clear() {
  bytes_.clear();
  first_message_ = 0;
  message_count_ = 0;
}

}  // namespace sdh::sim
