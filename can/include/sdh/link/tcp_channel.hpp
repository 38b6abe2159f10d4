// SPDX-License-Identifier: Apache-2.0
#pragma once
// The same byte stream over TCP, as SDH2 firmware ≥ 0.0.3.2 serves both its joint controller
// (port 23 by default) and its tactile controller (port 13000). Non-blocking connect, and
// reconnection with backoff whenever the connection fails or the far end closes it.

#include "sdh/link/byte_channel.hpp"
#include "sdh/link/byte_queue.hpp"

#include <sys/socket.h>

#include <cstdint>
#include <optional>
#include <string>

namespace sdh::link {

constexpr std::uint16_t kSdh2TcpPort = 23;
constexpr std::uint16_t kTactileTcpPort = 13000;

struct TcpCounters {
  std::uint64_t connects = 0;
  std::uint64_t connect_failures = 0;
  std::uint64_t disconnects = 0;  ///< established connections that ended
  std::uint64_t bytes_received = 0;
  std::uint64_t bytes_sent = 0;
  std::uint64_t receive_overflow_stalls = 0;  ///< services that left bytes in the kernel: queue full
  int last_errno = 0;                         ///< of the last failure, for the operator's messages
};

class TcpByteChannel final : public ByteChannel {
 public:
  static constexpr std::size_t kQueueBytes = 4096;

  struct Timing {
    double connect_timeout_s = 2.0;
    double first_retry_s = 0.25;  ///< after a failure; doubles up to max_retry_s
    double max_retry_s = 4.0;
  };

  struct Opened;
  /// Resolves `host` (name or address) at start-up, so service() never waits on DNS. The
  /// first connection attempt happens on the first service().
  static Opened resolve(const std::string& host, std::uint16_t port, Timing timing);

  TcpByteChannel(TcpByteChannel&& other) noexcept;
  TcpByteChannel& operator=(TcpByteChannel&&) = delete;
  TcpByteChannel(const TcpByteChannel&) = delete;
  ~TcpByteChannel() override;

  std::size_t receive(std::span<std::uint8_t> out) override { return rx_.pop(out); }
  /// Refused (0) while disconnected: bytes meant for a connection that failed are not replayed
  /// into the next one, where they would arrive out of context.
  std::size_t send(std::span<const std::uint8_t> bytes) override;
  void service() override;
  bool connected() const override { return state_ == State::connected; }

  const TcpCounters& counters() const { return counters_; }

 private:
  enum class State : std::uint8_t { waiting, connecting, connected };

  TcpByteChannel(const sockaddr_storage& address, socklen_t length, Timing timing);
  void start_connect(double now_s);
  void finish_connect(double now_s);
  void fail(double now_s, int error);
  void transfer();

  sockaddr_storage address_{};
  socklen_t address_length_ = 0;
  Timing timing_;
  int fd_ = -1;
  State state_ = State::waiting;
  double next_attempt_s_ = 0.0;
  double connect_started_s_ = 0.0;
  double retry_s_ = 0.0;
  ByteQueue<kQueueBytes> rx_;
  ByteQueue<kQueueBytes> tx_;
  TcpCounters counters_{};
};

struct TcpByteChannel::Opened {
  std::optional<TcpByteChannel> channel;
  std::string error;
};

}  // namespace sdh::link
