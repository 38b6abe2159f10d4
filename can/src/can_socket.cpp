// SPDX-License-Identifier: Apache-2.0
#include "sdh/link/can_socket.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <utility>
#include <vector>

namespace sdh::link {

const char* to_string(BusState state) {
  switch (state) {
    case BusState::error_active: return "error-active";
    case BusState::error_warning: return "error-warning";
    case BusState::error_passive: return "error-passive";
    case BusState::bus_off: return "bus-off";
  }
  return "unknown";
}

namespace {

std::string bring_up_command(const std::string& interface) {
  if (interface.rfind("vcan", 0) == 0) {
    return "sudo modprobe vcan && sudo ip link add dev " + interface + " type vcan && sudo ip link set up " + interface;
  }
  return "sudo ip link set " + interface + " up type can bitrate 1000000";
}

std::string system_error(const std::string& what, int error) { return what + ": " + std::strerror(error); }

bool is_virtual(const std::string& interface) { return interface.rfind("vcan", 0) == 0; }

}  // namespace

std::string can_socket_refused_message(const std::string& interface, int error) {
  if (error != EAFNOSUPPORT) {
    return system_error("CAN interface " + interface + ": cannot open a raw CAN socket", error);
  }
  return "CAN interface " + interface + ": this kernel has no CAN support (a raw CAN socket: " + std::strerror(error) +
         "): load it with `sudo modprobe -a can_raw" + (is_virtual(interface) ? " vcan" : "") +
         "` (`lsmod | grep can` shows what is loaded); a kernel built without CAN (CONFIG_CAN_RAW), as in some "
         "containers and virtual machines, cannot reach a CAN bus at all: run on the hand's PC, or reach the "
         "emulator on TCP. See the README's Bring-up checklist";
}

std::string can_interface_missing_message(const std::string& interface, int error) {
  const std::string missing = "CAN interface " + interface + " does not exist (" + std::strerror(error) + ")";
  if (is_virtual(interface)) {
    return missing + ": a virtual CAN interface is made with `" + bring_up_command(interface) + "`";
  }
  return missing +
         ": check that the CAN adapter is plugged in and its driver loaded (`ip link show` lists the interfaces "
         "there are, `sudo dmesg | tail` names the driver that took the adapter), that the name is the one the "
         "configuration gives, and that systemd-networkd sets it up (the package's "
         "/usr/lib/systemd/network/80-sdh-teleop-can0.network, for can0; `networkctl status " +
         interface + "`). See the README's Bring-up checklist";
}

CanSocket::Opened CanSocket::open(const std::string& interface, std::span<const std::uint32_t> receive_ids) {
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    return {std::nullopt, can_socket_refused_message(interface, errno)};
  }
  CanSocket socket(fd);  // closes fd on every early return below

  if (interface.empty() || interface.size() >= IFNAMSIZ) {
    return {std::nullopt, "CAN interface '" + interface + "': not a valid interface name"};
  }
  const unsigned index = ::if_nametoindex(interface.c_str());
  if (index == 0) {
    return {std::nullopt, can_interface_missing_message(interface, errno)};
  }
  ifreq request{};
  std::strncpy(request.ifr_name, interface.c_str(), IFNAMSIZ - 1);
  if (::ioctl(fd, SIOCGIFFLAGS, &request) == 0 && !(request.ifr_flags & IFF_UP)) {
    return {std::nullopt, "CAN interface " + interface + ": the interface is down (bring it up with `" +
                              bring_up_command(interface) + "`)"};
  }

  // Standard data frames with exactly these IDs; extended and remote frames never reach us.
  std::vector<can_filter> filters;
  for (const std::uint32_t id : receive_ids) {
    filters.push_back({id & CAN_SFF_MASK, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG});
  }
  const can_err_mask_t error_mask = CAN_ERR_MASK;
  const int on = 1;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                   static_cast<socklen_t>(filters.size() * sizeof(can_filter))) != 0 ||
      ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &error_mask, sizeof error_mask) != 0 ||
      ::setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on) != 0 ||
      ::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0) {
    return {std::nullopt, system_error("CAN interface " + interface + ": cannot configure the socket", errno)};
  }

  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = static_cast<int>(index);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    return {std::nullopt, system_error("CAN interface " + interface + ": cannot bind", errno)};
  }
  return {std::move(socket), {}};
}

CanSocket::CanSocket(CanSocket&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), bus_state_(other.bus_state_), counters_(other.counters_) {}

CanSocket& CanSocket::operator=(CanSocket&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    bus_state_ = other.bus_state_;
    counters_ = other.counters_;
  }
  return *this;
}

CanSocket::~CanSocket() {
  if (fd_ >= 0) ::close(fd_);
}

SendResult CanSocket::send(const CanFrame& frame) {
  can_frame raw{};
  raw.can_id = frame.id & CAN_SFF_MASK;
  raw.len = frame.length <= 8 ? frame.length : 8;
  std::memcpy(raw.data, frame.data.data(), raw.len);
  if (::send(fd_, &raw, sizeof raw, MSG_DONTWAIT) == static_cast<ssize_t>(sizeof raw)) {
    ++counters_.frames_sent;
    return SendResult::sent;
  }
  if (errno == ENOBUFS || errno == EAGAIN) {
    ++counters_.send_would_block;
    return SendResult::would_block;
  }
  ++counters_.send_errors;
  return SendResult::failed;
}

std::size_t CanSocket::receive(std::span<CanFrame> out) {
  std::size_t received = 0;
  while (received < out.size()) {
    can_frame raw{};
    iovec io{&raw, sizeof raw};
    alignas(cmsghdr) std::uint8_t control[CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))];
    msghdr message{};
    message.msg_iov = &io;
    message.msg_iovlen = 1;
    message.msg_control = control;
    message.msg_controllen = sizeof control;
    const ssize_t n = ::recvmsg(fd_, &message, MSG_DONTWAIT);
    if (n < 0) {
      if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) ++counters_.receive_errors;
      break;
    }
    std::int64_t stamp_ns = 0;
    for (cmsghdr* c = CMSG_FIRSTHDR(&message); c != nullptr; c = CMSG_NXTHDR(&message, c)) {
      if (c->cmsg_level != SOL_SOCKET) continue;
      if (c->cmsg_type == SO_TIMESTAMPNS) {
        timespec t{};
        std::memcpy(&t, CMSG_DATA(c), sizeof t);
        stamp_ns = std::int64_t{t.tv_sec} * 1'000'000'000 + t.tv_nsec;
      } else if (c->cmsg_type == SO_RXQ_OVFL) {
        std::memcpy(&counters_.kernel_drops, CMSG_DATA(c), sizeof counters_.kernel_drops);
      }
    }
    if (n != static_cast<ssize_t>(sizeof raw) || raw.len > 8) {
      ++counters_.malformed_frames;
      continue;
    }
    std::array<std::uint8_t, 8> data{};
    std::memcpy(data.data(), raw.data, raw.len);
    if (raw.can_id & CAN_ERR_FLAG) {
      note_error_frame(raw.can_id, data);
      continue;
    }
    if (raw.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG)) {
      ++counters_.malformed_frames;
      continue;
    }
    out[received++] = CanFrame{raw.can_id & CAN_SFF_MASK, raw.len, data, stamp_ns};
    ++counters_.frames_received;
  }
  return received;
}

void CanSocket::note_error_frame(std::uint32_t id, const std::array<std::uint8_t, 8>& data) {
  ++counters_.error_frames;
  if (id & CAN_ERR_RESTARTED) {
    ++counters_.restarts;
    bus_state_ = BusState::error_active;
  }
  if (id & CAN_ERR_BUSOFF) {
    if (bus_state_ != BusState::bus_off) ++counters_.bus_off_events;
    bus_state_ = BusState::bus_off;
    return;
  }
  if (id & CAN_ERR_CRTL) {
    // data[1] says which state the controller entered; the most severe flag wins.
    const std::uint8_t crtl = data[1];
    if (crtl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) {
      bus_state_ = BusState::error_passive;
    } else if (crtl & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) {
      bus_state_ = BusState::error_warning;
    } else if (crtl & CAN_ERR_CRTL_ACTIVE) {
      bus_state_ = BusState::error_active;
    }
  }
}

}  // namespace sdh::link
