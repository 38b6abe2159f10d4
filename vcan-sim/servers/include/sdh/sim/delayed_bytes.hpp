// SPDX-License-Identifier: Apache-2.0
#pragma once
// Replies waiting for their moment: a controller answers a few milliseconds after the request,
// and the emulator must not block to imitate that. Messages go in with the time they are due and
// come out, in order, once poll time has reached it; a message the channel takes only in part
// keeps its rest for the next release. Fixed capacity, no allocation.

#include "sdh/link/byte_channel.hpp"
#include "sdh/link/byte_queue.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace sdh::sim {

class DelayedBytes {
 public:
  static constexpr std::size_t kCapacityBytes = 8192;
  static constexpr std::size_t kMaxMessages = 64;

  /// Queues `bytes` as one message due at `due_s`; false (nothing queued) when it does not fit.
  bool push(std::span<const std::uint8_t> bytes, double due_s);

  /// Sends every message due by `now_s`, in order, as far as `channel` takes them. A message
  /// that is not due holds back the ones behind it: a byte stream keeps its order.
  void release(double now_s, link::ByteChannel& channel);

  void clear();

 private:
  struct Message {
    double due_s = 0.0;
    std::size_t remaining = 0;  ///< bytes of it still in bytes_
  };

  link::ByteQueue<kCapacityBytes> bytes_;
  std::array<Message, kMaxMessages> messages_{};
  std::size_t first_message_ = 0;
  std::size_t message_count_ = 0;
};

}  // namespace sdh::sim
