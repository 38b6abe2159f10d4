// SPDX-License-Identifier: Apache-2.0
#include "sdh/sim/can_error_injector.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <unistd.h>

#include <cerrno>

namespace sdh::sim {

CanErrorInjector::Opened CanErrorInjector::open(const std::string& interface) {
  link::CanSocket::Opened opened = link::CanSocket::open(interface, {});
  if (!opened.socket) return {std::nullopt, opened.error};
  return {CanErrorInjector(std::move(*opened.socket)), ""};
}

bool CanErrorInjector::inject(CanErrorKind kind) {
  can_frame frame{};
  frame.len = CAN_ERR_DLC;
  switch (kind) {
    case CanErrorKind::warning:
      frame.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL;
      frame.data[1] = CAN_ERR_CRTL_TX_WARNING | CAN_ERR_CRTL_RX_WARNING;
      break;
    case CanErrorKind::passive:
      frame.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL;
      frame.data[1] = CAN_ERR_CRTL_TX_PASSIVE | CAN_ERR_CRTL_RX_PASSIVE;
      break;
    case CanErrorKind::active:
      frame.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL;
      frame.data[1] = CAN_ERR_CRTL_ACTIVE;
      break;
    case CanErrorKind::bus_off: frame.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF; break;
    case CanErrorKind::restarted: frame.can_id = CAN_ERR_FLAG | CAN_ERR_RESTARTED; break;
  }
  // CanSocket sends data frames only; an error frame is written on its descriptor directly.
  if (::write(socket_.fd(), &frame, sizeof frame) != static_cast<ssize_t>(sizeof frame)) {
    counters_.last_errno = errno;
    ++counters_.failed;
    return false;
  }
  ++counters_.sent;
  return true;
}

}  // namespace sdh::sim
