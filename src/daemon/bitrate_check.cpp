// SPDX-License-Identifier: Apache-2.0
#include "bitrate_check.hpp"

#include "sdh/link/can_link_query.hpp"

namespace sdh::daemon {

namespace {

using Action = BitrateVerdict::Action;

/// What the controller is doing, for the journal: ", error-active, restart-ms 100".
std::string controller_details(const link::CanLinkInfo& info) {
  std::string text;
  if (info.state) text += std::string(", ") + link::to_string(*info.state);
  if (info.restart_ms) text += ", restart-ms " + std::to_string(*info.restart_ms);
  return text;
}

/// A mismatch (or a bitrate that cannot be known), worded for the setting that decides it.
BitrateVerdict mismatch(const LinkConfig& link, const std::string& problem) {
  const std::string fix =
      "the hand runs at " + std::to_string(link.bitrate) + " bit/s (links.joints.bitrate): set the interface with `" +
      set_bitrate_command(link.interface, link.bitrate) + "` or the sdh-teleop .network file for systemd-networkd";
  if (link.bitrate_check == BitrateCheck::warn) {
    return {Action::warn, problem + "; " + fix + " (links.joints.bitrate_check = \"warn\": starting anyway)"};
  }
  return {Action::refuse, problem + "; " + fix +
                              " (links.joints.bitrate_check = \"refuse\": the joint link stays closed; "
                              "\"warn\" starts anyway)"};
}

}  // namespace

std::string set_bitrate_command(const std::string& interface, std::uint32_t bitrate) {
  return "sudo ip link set " + interface + " down && sudo ip link set " + interface + " type can bitrate " +
         std::to_string(bitrate) + " restart-ms 100 && sudo ip link set " + interface + " up";
}

BitrateVerdict judge_bitrate(const link::CanLinkInfo& info, const LinkConfig& link) {
  const std::string& name = link.interface;
  if (info.is_virtual()) return {Action::accept, name + ": virtual CAN (" + info.kind + "), no bitrate to check"};
  if (link.bitrate_check == BitrateCheck::off)
    return {Action::accept, name + ": bitrate not checked (bitrate_check = \"off\")"};
  if (info.kind != "can") {
    const std::string kind = info.kind.empty() ? "of no kind" : "of kind \"" + info.kind + "\"";
    return mismatch(link, name + " is a link " + kind + ", not a CAN controller whose bitrate can be read");
  }
  if (!info.bitrate) return mismatch(link, name + " reports no bitrate: it was never set");
  if (*info.bitrate != link.bitrate) {
    return mismatch(link, name + " runs at " + std::to_string(*info.bitrate) + " bit/s");
  }
  const std::string running = name + ": CAN at " + std::to_string(*info.bitrate) + " bit/s" + controller_details(info);
  if (info.state == link::CanControllerState::bus_off) {
    return {Action::warn,
            running + ": the controller is off the bus; it restarts " +
                (info.restart_ms.value_or(0) > 0 ? "by itself"
                                                 : "only with `sudo ip link set " + name + " type can restart`")};
  }
  if (info.restart_ms.value_or(0) == 0) {
    return {Action::warn, running + ": after a bus-off the controller stays off until restarted by hand (`" +
                              set_bitrate_command(name, link.bitrate) + "` sets restart-ms 100)"};
  }
  return {Action::accept, running};
}

BitrateVerdict check_joint_interface(const LinkConfig& link) {
  if (link.transport != Transport::can || link.bitrate_check == BitrateCheck::off) {
    return {Action::accept, {}};
  }
  const link::ParsedLinkInfo queried = link::query_can_link(link.interface);
  if (!queried.info) return mismatch(link, queried.error);
  return judge_bitrate(*queried.info, link);
}

}  // namespace sdh::daemon
