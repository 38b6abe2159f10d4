// SPDX-License-Identifier: Apache-2.0
#pragma once
// The same byte stream over RS-232, as a real hand is wired: the DSACON32m tactile controller
// and the SDH2 joint controller each have a serial port, usually reached through a USB-serial
// adapter at 115200 baud. The device is opened exclusively in raw mode, 8N1, without flow
// control. A device that goes away (an adapter unplugged, a cable pulled out of it) closes the
// channel, and opening is retried with backoff, so an adapter that comes back is used again; a
// /dev/serial/by-id/... path follows the adapter whichever ttyUSB number it gets.

#include "sdh/link/byte_channel.hpp"
#include "sdh/link/byte_queue.hpp"

#include <sys/types.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace sdh::link {

struct SerialCounters {
  std::uint64_t opens = 0;
  std::uint64_t open_failures = 0;
  std::uint64_t disconnects = 0;  ///< open devices that went away
  std::uint64_t bytes_received = 0;
  std::uint64_t bytes_sent = 0;
  std::uint64_t receive_overflow_stalls = 0;  ///< services that left bytes in the kernel: queue full
  int last_errno = 0;                         ///< of the last failure, for the operator's messages
};

class SerialByteChannel final : public ByteChannel {
 public:
  static constexpr std::size_t kQueueBytes = 4096;
  /// What the SDH2 and the DSACON32m ship set to.
  static constexpr std::uint32_t kDefaultBaud = 115200;
  /// The standard rates a USB-serial adapter offers; others are refused rather than rounded.
  static constexpr std::array<std::uint32_t, 8> kSupportedBauds{9600,   19200,  38400,  57600,
                                                                115200, 230400, 460800, 921600};
  static constexpr bool supports_baud(std::uint32_t baud) {
    return std::find(kSupportedBauds.begin(), kSupportedBauds.end(), baud) != kSupportedBauds.end();
  }
  /// "9600, 19200, ...", for messages.
  static std::string supported_bauds();

  struct Timing {
    double first_retry_s = 0.25;  ///< after a failure; doubles up to max_retry_s
    double max_retry_s = 4.0;
    /// How often the open device is compared with what `device` names now: a by-id link
    /// re-pointed at another adapter, or removed, is followed even when the old one never hung up.
    double node_check_s = 1.0;
  };

  struct Opened;
  /// Start-up: checks the baud and tries the device once. A baud not in kSupportedBauds, a path
  /// that is not a terminal, or one the daemon may not open is refused with a message naming the
  /// device. A device that is missing or busy is not an error: service() keeps trying.
  static Opened open(const std::string& device, std::uint32_t baud, Timing timing);

  SerialByteChannel(SerialByteChannel&& other) noexcept;
  SerialByteChannel& operator=(SerialByteChannel&&) = delete;
  SerialByteChannel(const SerialByteChannel&) = delete;
  ~SerialByteChannel() override;

  std::size_t receive(std::span<std::uint8_t> out) override { return rx_.pop(out); }
  /// Refused (0) while the device is closed, as over TCP: bytes meant for a device that went
  /// away are not replayed into the next one.
  std::size_t send(std::span<const std::uint8_t> bytes) override;
  /// Retries opening when due; otherwise watches for the device going away and moves bytes.
  /// Opening is a system call that a USB adapter's driver may take milliseconds over; it only
  /// happens while the link is down, when the tick has nothing else to do on it.
  void service() override;
  bool connected() const override { return fd_ >= 0; }

  const std::string& device() const { return device_; }
  std::uint32_t baud() const { return baud_; }
  const SerialCounters& counters() const { return counters_; }

 private:
  SerialByteChannel(std::string device, std::uint32_t baud, Timing timing);
  /// Opens and configures the device; returns 0, or the errno of the step that failed.
  int open_device(double now_s);
  void fail(double now_s, int error);
  /// Whether `device_` still names the device that is open; sets `error` when not.
  bool node_unchanged(int& error) const;
  void transfer(double now_s);

  std::string device_;
  std::uint32_t baud_;
  Timing timing_;
  int fd_ = -1;
  dev_t open_rdev_ = 0;  ///< the device number of what is open
  double next_attempt_s_ = 0.0;
  double next_node_check_s_ = 0.0;
  double retry_s_ = 0.0;
  ByteQueue<kQueueBytes> rx_;
  ByteQueue<kQueueBytes> tx_;
  SerialCounters counters_{};
};

struct SerialByteChannel::Opened {
  std::optional<SerialByteChannel> channel;
  std::string error;
};

}  // namespace sdh::link
