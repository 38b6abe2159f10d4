// SPDX-License-Identifier: Apache-2.0
#pragma once
// The emulator's end of a serial link: the master of a pseudo-terminal, as a ByteChannel, with a
// symbolic link to its slave where the daemon's configuration names a device, the way udev's
// /dev/serial/by-id/... names a USB-serial adapter. The daemon's SerialByteChannel opens the
// link as it would a real port. The peer is whoever holds the slave open: without one, send()
// refuses, as TcpListenChannel does without a client, so that no stale reply waits in the
// terminal for the next program to open it.
//
// unplug() and plug() imitate pulling the adapter out and putting it back: the master closes
// (the slave's holder sees a hang-up and the slave's node goes) and the link is removed, then a
// new pseudo-terminal comes and the link points at it. Non-blocking, no allocation after open().

#include "sdh/link/byte_channel.hpp"
#include "sdh/link/byte_queue.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace sdh::sim {

struct PtyCounters {
  std::uint64_t peer_opens = 0;   ///< times a program opened the slave with nobody else on it
  std::uint64_t peer_closes = 0;  ///< times the last holder of the slave closed it
  std::uint64_t unplugs = 0;
  std::uint64_t bytes_received = 0;
  std::uint64_t bytes_sent = 0;
  int last_errno = 0;
};

class PtyChannel final : public link::ByteChannel {
 public:
  static constexpr std::size_t kQueueBytes = 4096;

  struct Opened;
  /// Start-up only: a pseudo-terminal and a symbolic link at `link_path` to its slave. A symbolic
  /// link already there (left by an emulator that was killed) is replaced; anything else there is
  /// refused. The error names the path and the system's reason.
  static Opened open(const std::string& link_path);

  PtyChannel(PtyChannel&& other) noexcept;
  PtyChannel& operator=(PtyChannel&&) = delete;
  PtyChannel(const PtyChannel&) = delete;
  /// Closes the master and removes the link.
  ~PtyChannel() override;

  std::size_t receive(std::span<std::uint8_t> out) override { return rx_.pop(out); }
  /// Refused (0) while nobody holds the slave open.
  std::size_t send(std::span<const std::uint8_t> bytes) override;
  /// Notices a peer coming or going, then moves bytes both ways as far as the terminal allows.
  void service() override;
  bool connected() const override { return peer_; }

  /// The adapter pulled out: the master closed, the link removed, what was queued lost.
  void unplug();
  /// The adapter back: a new pseudo-terminal, the link pointed at its slave. False (last_errno
  /// set) when the system refuses one.
  bool plug();
  bool plugged() const { return master_fd_ >= 0; }

  /// "/dev/pts/N" while plugged.
  const char* slave_path() const { return slave_path_.data(); }
  const std::string& link_path() const { return link_path_; }
  const PtyCounters& counters() const { return counters_; }

 private:
  explicit PtyChannel(const std::string& link_path);
  /// A new master, and the link at its slave; returns 0 or the errno of the step that failed.
  int make_terminal();
  void lose_peer();
  void transfer();

  std::string link_path_;
  std::string staging_path_;  ///< the new link is made here, then renamed over link_path_
  int master_fd_ = -1;
  std::array<char, 64> slave_path_{};
  bool peer_ = false;
  link::ByteQueue<kQueueBytes> rx_;
  link::ByteQueue<kQueueBytes> tx_;
  PtyCounters counters_{};
};

struct PtyChannel::Opened {
  std::optional<PtyChannel> channel;
  std::string error;
};

}  // namespace sdh::sim
