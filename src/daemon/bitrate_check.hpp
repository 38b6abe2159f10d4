// SPDX-License-Identifier: Apache-2.0
#pragma once
// The joint link's CAN interface checked against the hand's bitrate before the daemon sends on
// it: a controller at another bitrate never hears the hand, and its error frames disturb the
// bus. What the kernel reports (can_link_info.hpp) is judged here, without I/O, so every case
// is tested; check_joint_interface() asks the kernel and judges.

#include "config.hpp"

#include "sdh/link/can_link_info.hpp"

#include <cstdint>
#include <string>

namespace sdh::daemon {

struct BitrateVerdict {
  enum class Action : std::uint8_t { accept, warn, refuse };
  Action action = Action::accept;
  /// For the journal: what the interface is, and with warn or refuse, what is wrong and the
  /// command that fixes it.
  std::string message;
};

/// `info` is what the kernel said about `link.interface`. A virtual CAN (vcan, vxcan) has no
/// bitrate and is accepted as such; a real controller must run at `link.bitrate`, else
/// `link.bitrate_check` decides. A controller that will not restart by itself after a bus-off
/// (restart-ms 0) or is bus-off now is accepted with a warning whatever the setting: the
/// bus_off fault covers it once error frames arrive.
BitrateVerdict judge_bitrate(const link::CanLinkInfo& info, const LinkConfig& link);

/// Asks the kernel about the joint link's interface and judges it; accepts at once with
/// bitrate_check = "off" or a link not on CAN. A kernel that cannot be asked (no netlink) is
/// judged as a controller of unknown bitrate.
BitrateVerdict check_joint_interface(const LinkConfig& link);

/// The commands that set the interface to `bitrate`, as the README and the .network file do.
std::string set_bitrate_command(const std::string& interface, std::uint32_t bitrate);

}  // namespace sdh::daemon
