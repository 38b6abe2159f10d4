// SPDX-License-Identifier: Apache-2.0
#pragma once
// One of the hand's links as the daemon opens it from the configuration: a CAN byte channel on
// an interface and a pair of IDs, a TCP connection, or a serial port. Opening happens at
// start-up, off the real-time thread; the control tick then sees only a ByteChannel and whether
// CAN is bus-off.

#include "config.hpp"

#include "sdh/link/byte_channel.hpp"
#include "sdh/link/can_byte_channel.hpp"
#include "sdh/link/serial_channel.hpp"
#include "sdh/link/tcp_channel.hpp"

#include <optional>
#include <string>
#include <variant>

namespace sdh::daemon {

class HandTransport {
  using Channel = std::variant<link::CanByteChannel, link::TcpByteChannel, link::SerialByteChannel>;

 public:
  struct Opened;
  /// `name` says which link in messages ("joint link", "tactile link").
  static Opened open(const LinkConfig& config, const std::string& name);

  link::ByteChannel& channel();
  /// Whether the link's CAN controller is off the bus (never, over TCP or serial).
  bool bus_off() const;
  /// The errno of the last failure to connect or to open the port, or of the connection or
  /// port that went away (0: none yet); over CAN 0, whose losses are bus states.
  int last_errno() const;
  /// "can0 IDs 0x02A/0x02B", "192.168.1.42:23" or "serial /dev/ttyUSB0 at 115200 baud".
  const std::string& description() const { return description_; }

 private:
  HandTransport(Channel channel, std::string description)
      : channel_(std::move(channel)), description_(std::move(description)) {}

  Channel channel_;
  std::string description_;
};

struct HandTransport::Opened {
  std::optional<HandTransport> transport;
  std::string error;
};

}  // namespace sdh::daemon
