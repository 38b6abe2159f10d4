// SPDX-License-Identifier: Apache-2.0
#pragma once
// What the kernel says about a CAN network interface in its rtnetlink reply to RTM_GETLINK: the
// link's kind (IFLA_LINKINFO → IFLA_INFO_KIND: "can" for a real controller, "vcan" or "vxcan"
// for a virtual one), and for a real controller its bitrate and state (IFLA_INFO_DATA →
// IFLA_CAN_BITTIMING, IFLA_CAN_STATE, IFLA_CAN_RESTART_MS). A pure parser of the reply's
// bytes, so that it is tested on hand-built messages; can_link_query.hpp asks the kernel.

#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace sdh::link {

/// The controller's state as the driver reports it (linux/can/netlink.h, enum can_state).
enum class CanControllerState : std::uint8_t {
  error_active = 0,
  error_warning = 1,
  error_passive = 2,
  bus_off = 3,
  stopped = 4,  ///< the interface is down
  sleeping = 5,
};

const char* to_string(CanControllerState state);

struct CanLinkInfo {
  std::string name;  ///< IFLA_IFNAME
  bool up = false;   ///< IFF_UP
  /// IFLA_INFO_KIND: "can", "vcan", "vxcan", ...; empty when the link has no IFLA_LINKINFO.
  std::string kind;
  /// Set on a real controller once a bitrate has been configured; a virtual CAN has none.
  std::optional<std::uint32_t> bitrate;
  std::optional<CanControllerState> state;
  /// How long after a bus-off the driver restarts the controller by itself; 0: never.
  std::optional<std::uint32_t> restart_ms;

  /// vcan and vxcan: software buses with no bit timing at all.
  bool is_virtual() const { return kind == "vcan" || kind == "vxcan"; }
};

struct ParsedLinkInfo {
  std::optional<CanLinkInfo> info;
  std::string error;     ///< what was wrong with the reply, when info is empty
  int error_number = 0;  ///< the kernel's errno from an NLMSG_ERROR reply (ENODEV: no such interface)
};

/// Parses the bytes of the kernel's reply to RTM_GETLINK for one interface: one netlink message,
/// RTM_NEWLINK (or NLMSG_ERROR). Attributes it does not know are skipped; anything truncated or
/// overrunning its container is refused with what was wrong.
ParsedLinkInfo parse_link_reply(std::span<const std::uint8_t> bytes);

}  // namespace sdh::link
