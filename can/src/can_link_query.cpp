// SPDX-License-Identifier: Apache-2.0
#include "sdh/link/can_link_query.hpp"

#include <linux/if_link.h>
#include <linux/netlink.h>
#include <linux/rtnetlink.h>
#include <net/if.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

namespace sdh::link {

namespace {

/// RTM_GETLINK for one interface, named by IFLA_IFNAME (no index lookup that could race a rename).
struct LinkRequest {
  nlmsghdr header;
  ifinfomsg link;
  rtattr name_attribute;
  std::array<char, IFNAMSIZ> name;
};

ParsedLinkInfo failure(const std::string& interface, const std::string& what, int error_number) {
  return {std::nullopt, "CAN interface " + interface + ": " + what + ": " + std::strerror(error_number), error_number};
}

}  // namespace

ParsedLinkInfo query_can_link(const std::string& interface) {
  if (interface.empty() || interface.size() >= IFNAMSIZ) {
    return {std::nullopt, "CAN interface '" + interface + "': not a valid interface name"};
  }
  const int fd = ::socket(AF_NETLINK, SOCK_RAW | SOCK_CLOEXEC, NETLINK_ROUTE);
  if (fd < 0) return failure(interface, "cannot open a netlink socket to read its bitrate", errno);
  // The kernel answers at once; the bound only keeps a broken kernel from hanging the start.
  const timeval timeout{1, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);

  LinkRequest request{};
  request.header.nlmsg_len = sizeof request;
  request.header.nlmsg_type = RTM_GETLINK;
  request.header.nlmsg_flags = NLM_F_REQUEST;
  request.header.nlmsg_seq = 1;
  request.link.ifi_family = AF_UNSPEC;
  request.name_attribute.rta_len = RTA_LENGTH(sizeof request.name);
  request.name_attribute.rta_type = IFLA_IFNAME;
  std::memcpy(request.name.data(), interface.c_str(), interface.size() + 1);

  sockaddr_nl kernel{};
  kernel.nl_family = AF_NETLINK;
  if (::sendto(fd, &request, sizeof request, 0, reinterpret_cast<const sockaddr*>(&kernel), sizeof kernel) !=
      static_cast<ssize_t>(sizeof request)) {
    const int error = errno;
    ::close(fd);
    return failure(interface, "cannot ask the kernel for its link", error);
  }
  // One interface's record is a few kilobytes at most (statistics included).
  std::array<std::uint8_t, 16384> reply{};
  const ssize_t got = ::recv(fd, reply.data(), reply.size(), 0);
  const int error = errno;
  ::close(fd);
  if (got < 0) return failure(interface, "no answer from the kernel about its link", error);
  ParsedLinkInfo parsed = parse_link_reply(std::span(reply.data(), static_cast<std::size_t>(got)));
  if (!parsed.info) parsed.error = "CAN interface " + interface + ": " + parsed.error;
  return parsed;
}

}  // namespace sdh::link
