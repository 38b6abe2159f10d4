// SPDX-License-Identifier: Apache-2.0
#include "sdh/link/can_link_info.hpp"

#include <linux/can/netlink.h>
#include <linux/if_link.h>
#include <linux/netlink.h>
#include <linux/rtnetlink.h>
#include <net/if.h>

#include <cstring>

namespace sdh::link {

const char* to_string(CanControllerState state) {
  switch (state) {
    case CanControllerState::error_active: return "error-active";
    case CanControllerState::error_warning: return "error-warning";
    case CanControllerState::error_passive: return "error-passive";
    case CanControllerState::bus_off: return "bus-off";
    case CanControllerState::stopped: return "stopped";
    case CanControllerState::sleeping: return "sleeping";
  }
  return "unknown";
}

namespace {

using Bytes = std::span<const std::uint8_t>;

// Headers are copied out rather than cast in place: a receive buffer promises no alignment.
template <class T>
T read_as(Bytes bytes) {
  T value{};
  std::memcpy(&value, bytes.data(), sizeof value);
  return value;
}

std::string text_of(Bytes payload) {
  const auto* chars = reinterpret_cast<const char*>(payload.data());
  return std::string(chars, ::strnlen(chars, payload.size()));
}

/// Calls `take(type, payload)` for each attribute in `area`; false, with `error` set, when one
/// is shorter than its header or runs past the area. `where` names the area in the message.
template <class Take>
bool each_attribute(Bytes area, const char* where, std::string& error, Take&& take) {
  std::size_t offset = 0;
  while (area.size() - offset >= sizeof(rtattr)) {
    const auto attribute = read_as<rtattr>(area.subspan(offset));
    if (attribute.rta_len < sizeof(rtattr) || attribute.rta_len > area.size() - offset) {
      error = std::string("attribute ") + std::to_string(attribute.rta_type & NLA_TYPE_MASK) + " in " + where +
              " claims " + std::to_string(attribute.rta_len) + " bytes, " + std::to_string(area.size() - offset) +
              " are left";
      return false;
    }
    take(attribute.rta_type & NLA_TYPE_MASK, area.subspan(offset + RTA_LENGTH(0), attribute.rta_len - RTA_LENGTH(0)));
    offset += RTA_ALIGN(attribute.rta_len);
    if (offset > area.size()) break;  // the last attribute's padding may be left out
  }
  return true;
}

bool take_can_data(Bytes data, CanLinkInfo& info, std::string& error) {
  return each_attribute(data, "IFLA_INFO_DATA", error, [&](unsigned type, Bytes payload) {
    if (type == IFLA_CAN_BITTIMING && payload.size() >= sizeof(can_bittiming)) {
      // A controller whose bitrate was never set reports 0: no bitrate.
      const std::uint32_t bitrate = read_as<can_bittiming>(payload).bitrate;
      if (bitrate != 0) info.bitrate = bitrate;
    } else if (type == IFLA_CAN_STATE && payload.size() >= sizeof(std::uint32_t)) {
      // A state a later kernel may add stays unknown rather than being misnamed.
      if (const auto state = read_as<std::uint32_t>(payload); state <= CAN_STATE_SLEEPING) {
        info.state = static_cast<CanControllerState>(state);
      }
    } else if (type == IFLA_CAN_RESTART_MS && payload.size() >= sizeof(std::uint32_t)) {
      info.restart_ms = read_as<std::uint32_t>(payload);
    }
  });
}

}  // namespace

ParsedLinkInfo parse_link_reply(Bytes bytes) {
  if (bytes.size() < sizeof(nlmsghdr)) {
    return {std::nullopt, "reply of " + std::to_string(bytes.size()) + " bytes, shorter than a netlink header"};
  }
  const auto header = read_as<nlmsghdr>(bytes);
  if (header.nlmsg_len < sizeof(nlmsghdr) || header.nlmsg_len > bytes.size()) {
    return {std::nullopt, "netlink message claims " + std::to_string(header.nlmsg_len) + " bytes, " +
                              std::to_string(bytes.size()) + " arrived"};
  }
  const Bytes body = bytes.subspan(NLMSG_HDRLEN, header.nlmsg_len - NLMSG_HDRLEN);
  if (header.nlmsg_type == NLMSG_ERROR) {
    if (body.size() < sizeof(nlmsgerr)) return {std::nullopt, "truncated netlink error message"};
    const int error_number = -read_as<nlmsgerr>(body).error;
    if (error_number == 0) return {std::nullopt, "an acknowledgement where the link was expected"};
    return {std::nullopt, std::string("the kernel refused the request: ") + std::strerror(error_number), error_number};
  }
  if (header.nlmsg_type != RTM_NEWLINK) {
    return {std::nullopt, "netlink message of type " + std::to_string(header.nlmsg_type) + ", not RTM_NEWLINK"};
  }
  if (body.size() < NLMSG_ALIGN(sizeof(ifinfomsg))) return {std::nullopt, "RTM_NEWLINK without its ifinfomsg"};

  CanLinkInfo info;
  info.up = (read_as<ifinfomsg>(body).ifi_flags & IFF_UP) != 0;
  std::string error;
  Bytes can_data;
  const bool ok = each_attribute(
      body.subspan(NLMSG_ALIGN(sizeof(ifinfomsg))), "RTM_NEWLINK", error, [&](unsigned type, Bytes payload) {
        if (type == IFLA_IFNAME) {
          info.name = text_of(payload);
        } else if (type == IFLA_LINKINFO) {
          // A malformed nested attribute leaves `error` set, which refuses the whole reply below.
          each_attribute(payload, "IFLA_LINKINFO", error, [&](unsigned inner, Bytes inner_payload) {
            if (inner == IFLA_INFO_KIND) info.kind = text_of(inner_payload);
            if (inner == IFLA_INFO_DATA) can_data = inner_payload;
          });
        }
      });
  if (!ok || !error.empty()) return {std::nullopt, error};
  // IFLA_INFO_DATA's attributes are numbered per kind: they are the CAN ones only on a "can" link.
  if (info.kind == "can" && !take_can_data(can_data, info, error)) return {std::nullopt, error};
  return {info, {}};
}

}  // namespace sdh::link
