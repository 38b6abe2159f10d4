// SPDX-License-Identifier: Apache-2.0
#pragma once
// Writes CAN error frames onto a bus, as a controller reports a degrading bus: every raw socket
// on the interface that asked for error frames (the daemon's CanSocket does) sees them and
// changes its bus state. Needs only a raw socket, so it works on vcan, where no controller
// produces error frames of its own. Non-blocking; start-up allocation only.

#include "sdh/link/can_socket.hpp"

#include <cstdint>
#include <optional>
#include <string>

namespace sdh::sim {

/// The state an error frame announces (linux/can/error.h classes).
enum class CanErrorKind : std::uint8_t {
  warning,    ///< CAN_ERR_CRTL, TX and RX error counters past the warning level
  passive,    ///< CAN_ERR_CRTL, TX and RX error passive
  active,     ///< CAN_ERR_CRTL, back to error active
  bus_off,    ///< CAN_ERR_BUSOFF
  restarted,  ///< CAN_ERR_RESTARTED: the controller came back from bus-off
};

struct CanErrorCounters {
  std::uint64_t sent = 0;
  std::uint64_t failed = 0;  ///< the kernel refused the frame (queue full, interface down)
  int last_errno = 0;
};

class CanErrorInjector {
 public:
  struct Opened;
  /// Opens a raw socket on `interface` that receives nothing. The error names the interface.
  static Opened open(const std::string& interface);

  /// Writes one error frame of `kind`; false when the kernel did not take it (counted).
  bool inject(CanErrorKind kind);

  const CanErrorCounters& counters() const { return counters_; }

 private:
  explicit CanErrorInjector(link::CanSocket socket) : socket_(std::move(socket)) {}

  link::CanSocket socket_;
  CanErrorCounters counters_{};
};

struct CanErrorInjector::Opened {
  std::optional<CanErrorInjector> injector;
  std::string error;
};

}  // namespace sdh::sim
