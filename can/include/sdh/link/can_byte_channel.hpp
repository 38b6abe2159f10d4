// SPDX-License-Identifier: Apache-2.0
#pragma once
// A byte stream over a pair of CAN IDs, as the SDH2 carries its protocol: outgoing bytes cut
// into classic frames of up to 8 bytes on one ID, incoming frames on the other concatenated.
// Frame boundaries carry no meaning.

#include "sdh/link/byte_channel.hpp"
#include "sdh/link/byte_queue.hpp"
#include "sdh/link/can_socket.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace sdh::link {

/// The two IDs of one byte stream, named from the host's side.
struct CanStreamIds {
  std::uint32_t host_to_hand;
  std::uint32_t hand_to_host;
};

/// The SDH2 joint controller's own IDs (SDHLibrary's defaults, 42 and 43).
constexpr CanStreamIds kSdh2CanIds{0x02A, 0x02B};
/// The bitrates an SDH2 can be set to on CAN; it leaves the factory at the first, 1 Mbit/s.
constexpr std::array<std::uint32_t, 9> kSdh2CanBitrates{1'000'000, 800'000, 500'000, 250'000, 125'000,
                                                        100'000,   50'000,  20'000,  10'000};
/// The tactile controller's stream. No public client carries the DSACON32m protocol over CAN;
/// this project uses the next two IDs after the SDH2's, configurable where a bus needs others.
constexpr CanStreamIds kTactileCanIds{0x02C, 0x02D};

/// Which end of the stream this channel is: the daemon is the host, the emulator the hand.
enum class StreamEnd : std::uint8_t { host, hand };

struct CanChannelCounters {
  std::uint64_t bytes_received = 0;
  std::uint64_t bytes_sent = 0;
  std::uint64_t receive_overflow_bytes = 0;  ///< arrived while the receive queue was full: lost
};

class CanByteChannel final : public ByteChannel {
 public:
  static constexpr std::size_t kQueueBytes = 4096;
  /// Frames sent per service() at most, so one tick never floods the bus (at 1 Mbit/s a full
  /// classic frame takes about 0.13 ms on the wire).
  static constexpr int kDefaultFramesPerService = 16;

  struct Opened;
  /// Start-up only. The error names the interface and how to bring it up.
  static Opened open(const std::string& interface, CanStreamIds ids, StreamEnd end,
                     int frames_per_service = kDefaultFramesPerService);

  std::size_t receive(std::span<std::uint8_t> out) override { return rx_.pop(out); }
  std::size_t send(std::span<const std::uint8_t> bytes) override { return tx_.push(bytes); }
  void service() override;
  bool connected() const override { return socket_.bus_state() != BusState::bus_off; }

  const CanSocket& socket() const { return socket_; }
  const CanChannelCounters& counters() const { return counters_; }
  /// Bytes accepted by send() but not yet on the bus.
  std::size_t pending_bytes() const { return tx_.size(); }

 private:
  CanByteChannel(CanSocket socket, std::uint32_t send_id, int frames_per_service)
      : socket_(std::move(socket)), send_id_(send_id), frames_per_service_(frames_per_service) {}

  CanSocket socket_;
  std::uint32_t send_id_;
  int frames_per_service_;
  ByteQueue<kQueueBytes> rx_;
  ByteQueue<kQueueBytes> tx_;
  CanChannelCounters counters_{};
};

struct CanByteChannel::Opened {
  std::optional<CanByteChannel> channel;
  std::string error;
};

}  // namespace sdh::link
