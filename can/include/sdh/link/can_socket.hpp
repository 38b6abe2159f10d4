// SPDX-License-Identifier: Apache-2.0
#pragma once
// A SocketCAN raw socket for a real-time loop: non-blocking, filtered to the IDs in use, error
// frames decoded into the bus state, send pressure counted instead of waited on, and the
// kernel's receive-drop counter exposed.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace sdh::link {

/// A classic CAN frame with an 11-bit identifier.
struct CanFrame {
  std::uint32_t id = 0;
  std::uint8_t length = 0;
  std::array<std::uint8_t, 8> data{};
  /// When the kernel received it, in CLOCK_REALTIME nanoseconds (SO_TIMESTAMPNS). A clock of
  /// its own: never compare it with the control loop's monotonic time.
  std::int64_t kernel_receive_realtime_ns = 0;
};

/// The controller's fault confinement state, from the error frames it reports.
enum class BusState : std::uint8_t {
  error_active = 0,   ///< normal
  error_warning = 1,  ///< an error counter passed 96
  error_passive = 2,  ///< an error counter passed 127: the node may only send passive error flags
  bus_off = 3,        ///< transmit errors passed 255: the controller is off the bus until restarted
};

const char* to_string(BusState state);

struct CanCounters {
  std::uint64_t frames_received = 0;
  std::uint64_t frames_sent = 0;
  std::uint64_t send_would_block = 0;  ///< ENOBUFS or EAGAIN: the frame is retried on a later tick
  std::uint64_t send_errors = 0;       ///< any other send failure
  std::uint64_t receive_errors = 0;    ///< recvmsg failures other than "nothing waiting"
  std::uint64_t malformed_frames = 0;  ///< wrong size, remote or extended frames we never asked for
  std::uint64_t error_frames = 0;
  std::uint64_t bus_off_events = 0;
  std::uint64_t restarts = 0;      ///< the controller came back from bus-off
  std::uint32_t kernel_drops = 0;  ///< frames the kernel dropped for this socket (SO_RXQ_OVFL)
};

enum class SendResult : std::uint8_t { sent, would_block, failed };

/// What CanSocket::open says when the kernel refuses it a raw CAN socket; `error` is socket()'s
/// errno. EAFNOSUPPORT: this kernel has no CAN at all (not loaded, or built without it), which
/// no interface name can fix.
std::string can_socket_refused_message(const std::string& interface, int error);

/// What CanSocket::open says when no interface is called `interface`; `error` is
/// if_nametoindex's errno (ENODEV). For a real controller it points at the bring-up: the
/// adapter and its driver, `ip link show`, the systemd-networkd file the package ships for can0
/// and the README's Bring-up checklist; for a vcan name, how to make one.
std::string can_interface_missing_message(const std::string& interface, int error);

class CanSocket {
 public:
  struct Opened;

  /// Opens a raw socket on `interface`, receiving only the frames whose ID is in `receive_ids`
  /// (and error frames). Start-up only: on failure the message names the interface, gives the
  /// system's reason and the command that would fix it.
  static Opened open(const std::string& interface, std::span<const std::uint32_t> receive_ids);

  CanSocket(CanSocket&& other) noexcept;
  CanSocket& operator=(CanSocket&& other) noexcept;
  CanSocket(const CanSocket&) = delete;
  CanSocket& operator=(const CanSocket&) = delete;
  ~CanSocket();

  /// Never blocks. A full transmit queue gives `would_block` and is counted.
  SendResult send(const CanFrame& frame);

  /// Moves up to out.size() waiting data frames into `out` and returns how many; error frames
  /// met on the way update the bus state instead. Never blocks.
  std::size_t receive(std::span<CanFrame> out);

  BusState bus_state() const { return bus_state_; }
  const CanCounters& counters() const { return counters_; }
  int fd() const { return fd_; }

 private:
  explicit CanSocket(int fd) : fd_(fd) {}
  void note_error_frame(std::uint32_t id, const std::array<std::uint8_t, 8>& data);

  int fd_ = -1;
  BusState bus_state_ = BusState::error_active;
  CanCounters counters_{};
};

struct CanSocket::Opened {
  std::optional<CanSocket> socket;
  std::string error;  ///< empty on success
};

}  // namespace sdh::link
