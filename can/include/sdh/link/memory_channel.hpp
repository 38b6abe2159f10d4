// SPDX-License-Identifier: Apache-2.0
#pragma once
// Two ByteChannels joined back to back in memory: what one end sends, the other receives.
// For tests of the protocol layers, and for running the emulator in-process.

#include "sdh/link/byte_channel.hpp"
#include "sdh/link/byte_queue.hpp"

namespace sdh::link {

class MemoryPipe {
 public:
  static constexpr std::size_t kCapacity = 4096;
  using Queue = ByteQueue<kCapacity>;

  class End final : public ByteChannel {
   public:
    End(Queue& in, Queue& out) : in_(in), out_(out) {}
    std::size_t receive(std::span<std::uint8_t> bytes) override { return in_.pop(bytes); }
    std::size_t send(std::span<const std::uint8_t> bytes) override {
      const std::size_t n = out_.push(bytes);
      sent_bytes_ += n;
      sends_ += n > 0 ? 1 : 0;
      return n;
    }
    void service() override {}
    bool connected() const override { return true; }
    /// What this end has sent, and in how many sends: what a link's load on a bus is figured from
    /// (a CAN channel cuts each send into frames of up to 8 bytes).
    std::uint64_t sent_bytes() const { return sent_bytes_; }
    std::uint64_t sends() const { return sends_; }

   private:
    Queue& in_;
    Queue& out_;
    std::uint64_t sent_bytes_ = 0;
    std::uint64_t sends_ = 0;
  };

  End& host() { return host_; }
  End& hand() { return hand_; }

 private:
  Queue host_to_hand_;
  Queue hand_to_host_;
  End host_{hand_to_host_, host_to_hand_};
  End hand_{host_to_hand_, hand_to_host_};
};

}  // namespace sdh::link
