// SPDX-License-Identifier: Apache-2.0
#pragma once
// The emulator's end of a TCP link: a non-blocking listening socket that serves one client at a
// time as a ByteChannel, so that the daemon's TcpByteChannel or Schunk's own client software can
// be pointed at the emulated hand. A new client replaces the current one (the old connection is
// closed): a client that crashed without closing would otherwise lock everyone out until its
// connection timed out. Bytes received and not yet read stay queued across a replacement, as a
// half command stays in a real hand's buffer; bytes queued for the old client are dropped.
// Non-blocking, no allocation after open().

#include "sdh/link/byte_channel.hpp"
#include "sdh/link/byte_queue.hpp"

#include <cstdint>
#include <optional>
#include <string>

namespace sdh::sim {

/// Unprivileged defaults: the SDH2's own port 23 needs root, 13000 is the DSACON32m's own.
constexpr std::uint16_t kEmulatorSdh2TcpPort = 2323;
constexpr std::uint16_t kEmulatorTactileTcpPort = 13000;

struct TcpListenCounters {
  std::uint64_t accepted = 0;
  std::uint64_t replaced = 0;     ///< clients closed because a new one connected
  std::uint64_t disconnects = 0;  ///< clients that closed or failed
  std::uint64_t bytes_received = 0;
  std::uint64_t bytes_sent = 0;
  int last_errno = 0;
};

class TcpListenChannel final : public link::ByteChannel {
 public:
  static constexpr std::size_t kQueueBytes = 4096;

  struct Opened;
  /// Listens on `address` (IPv4 dotted quad; loopback by default) and `port` (0: any free port,
  /// see port()). Start-up only; the error names the address and the system's reason.
  static Opened open(std::uint16_t port, const std::string& address = "127.0.0.1");

  TcpListenChannel(TcpListenChannel&& other) noexcept;
  TcpListenChannel& operator=(TcpListenChannel&&) = delete;
  TcpListenChannel(const TcpListenChannel&) = delete;
  ~TcpListenChannel() override;

  std::size_t receive(std::span<std::uint8_t> out) override { return rx_.pop(out); }
  /// Refused (0) without a client: replies for nobody are not kept for the next one here.
  std::size_t send(std::span<const std::uint8_t> bytes) override;
  /// Accepts a waiting client, then moves bytes both ways as far as the socket allows.
  void service() override;
  bool connected() const override { return client_fd_ >= 0; }

  std::uint16_t port() const { return port_; }
  const TcpListenCounters& counters() const { return counters_; }

 private:
  TcpListenChannel(int listen_fd, std::uint16_t port) : listen_fd_(listen_fd), port_(port) {}
  void accept_waiting();
  void drop_client(int error);
  void transfer();

  int listen_fd_ = -1;
  int client_fd_ = -1;
  std::uint16_t port_ = 0;
  link::ByteQueue<kQueueBytes> rx_;
  link::ByteQueue<kQueueBytes> tx_;
  TcpListenCounters counters_{};
};

struct TcpListenChannel::Opened {
  std::optional<TcpListenChannel> channel;
  std::string error;
};

}  // namespace sdh::sim
