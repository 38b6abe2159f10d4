// SPDX-License-Identifier: Apache-2.0
// The rtnetlink link parser on messages built here byte by byte, as the kernel lays them out
// (linux/rtnetlink.h, linux/can/netlink.h): no kernel, no CAN needed.
#include "sdh/link/can_link_info.hpp"

#include <catch2/catch.hpp>

#include <linux/can/netlink.h>
#include <linux/if_link.h>
#include <linux/netlink.h>
#include <linux/rtnetlink.h>
#include <net/if.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <vector>

using namespace sdh::link;

namespace {

using Bytes = std::vector<std::uint8_t>;

void append(Bytes& out, const void* data, std::size_t size) {
  const std::size_t at = out.size();
  out.resize(at + size);
  if (size > 0) std::memcpy(out.data() + at, data, size);
}

void pad(Bytes& out) { out.resize(RTA_ALIGN(out.size()), 0); }

/// One attribute, its payload padded to 4 bytes as the kernel writes it.
Bytes attribute(unsigned type, const Bytes& payload) {
  Bytes out;
  const rtattr header{static_cast<unsigned short>(RTA_LENGTH(payload.size())), static_cast<unsigned short>(type)};
  append(out, &header, sizeof header);
  append(out, payload.data(), payload.size());
  pad(out);
  return out;
}

Bytes text(const std::string& s) { return Bytes(s.c_str(), s.c_str() + s.size() + 1); }

Bytes u32(std::uint32_t v) {
  Bytes out;
  append(out, &v, sizeof v);
  return out;
}

Bytes bittiming(std::uint32_t bitrate) {
  can_bittiming timing{};
  timing.bitrate = bitrate;
  timing.sample_point = 875;
  Bytes out;
  append(out, &timing, sizeof timing);
  return out;
}

/// Overwrites the length of the attribute that starts at `offset`.
void set_attribute_length(Bytes& bytes, std::size_t offset, unsigned short length) {
  rtattr header{};
  std::memcpy(&header, bytes.data() + offset, sizeof header);
  header.rta_len = length;
  std::memcpy(bytes.data() + offset, &header, sizeof header);
}

Bytes concat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const Bytes& p : parts) append(out, p.data(), p.size());
  return out;
}

/// An RTM_NEWLINK message with these attributes after its ifinfomsg.
Bytes new_link(const Bytes& attributes, unsigned flags = IFF_UP | IFF_RUNNING | IFF_NOARP) {
  ifinfomsg link{};
  link.ifi_family = AF_UNSPEC;
  link.ifi_type = 280;  // ARPHRD_CAN
  link.ifi_index = 3;
  link.ifi_flags = flags;
  nlmsghdr header{};
  header.nlmsg_len = static_cast<std::uint32_t>(NLMSG_HDRLEN + NLMSG_ALIGN(sizeof link) + attributes.size());
  header.nlmsg_type = RTM_NEWLINK;
  header.nlmsg_seq = 1;
  Bytes out;
  append(out, &header, sizeof header);
  append(out, &link, sizeof link);
  append(out, attributes.data(), attributes.size());
  return out;
}

/// The parts of a real controller's record the parser reads, amid ones it skips (MTU, qdisc).
Bytes can_link(const std::string& name, const Bytes& can_data) {
  return new_link(concat(
      {attribute(IFLA_IFNAME, text(name)), attribute(IFLA_MTU, u32(16)), attribute(IFLA_QDISC, text("pfifo_fast")),
       attribute(IFLA_LINKINFO | NLA_F_NESTED, concat({attribute(IFLA_INFO_KIND, text("can")),
                                                       attribute(IFLA_INFO_DATA | NLA_F_NESTED, can_data)}))}));
}

CanLinkInfo parsed(const Bytes& message) {
  const ParsedLinkInfo result = parse_link_reply(message);
  INFO(result.error);
  REQUIRE(result.info);
  return *result.info;
}

}  // namespace

TEST_CASE("A real controller's record gives its bitrate, state and restart-ms", "[can_link_info]") {
  const CanLinkInfo info = parsed(can_link("can0", concat({attribute(IFLA_CAN_BITTIMING, bittiming(1'000'000)),
                                                           attribute(IFLA_CAN_STATE, u32(CAN_STATE_ERROR_ACTIVE)),
                                                           attribute(IFLA_CAN_RESTART_MS, u32(100))})));
  CHECK(info.name == "can0");
  CHECK(info.up);
  CHECK(info.kind == "can");
  CHECK_FALSE(info.is_virtual());
  CHECK(info.bitrate == 1'000'000u);
  CHECK(info.state == CanControllerState::error_active);
  CHECK(info.restart_ms == 100u);
}

TEST_CASE("Each controller state the kernel reports is read, one it may add later stays unknown", "[can_link_info]") {
  CHECK(parsed(can_link("can0", attribute(IFLA_CAN_STATE, u32(CAN_STATE_BUS_OFF)))).state ==
        CanControllerState::bus_off);
  CHECK(parsed(can_link("can0", attribute(IFLA_CAN_STATE, u32(CAN_STATE_STOPPED)))).state ==
        CanControllerState::stopped);
  CHECK(parsed(can_link("can0", attribute(IFLA_CAN_STATE, u32(CAN_STATE_ERROR_PASSIVE)))).state ==
        CanControllerState::error_passive);
  CHECK_FALSE(parsed(can_link("can0", attribute(IFLA_CAN_STATE, u32(17)))).state);
  CHECK(std::string(to_string(CanControllerState::error_warning)) == "error-warning");
}

TEST_CASE("A controller whose bitrate was never set reports none", "[can_link_info]") {
  // The kernel leaves IFLA_CAN_BITTIMING out then; a driver may also send it zeroed.
  CHECK_FALSE(parsed(can_link("can0", attribute(IFLA_CAN_STATE, u32(CAN_STATE_STOPPED)))).bitrate);
  CHECK_FALSE(parsed(can_link("can0", attribute(IFLA_CAN_BITTIMING, bittiming(0)))).bitrate);
  const CanLinkInfo down = parsed(new_link(
      concat({attribute(IFLA_IFNAME, text("can1")), attribute(IFLA_LINKINFO, attribute(IFLA_INFO_KIND, text("can")))}),
      0));
  CHECK_FALSE(down.up);
  CHECK(down.kind == "can");
  CHECK_FALSE(down.bitrate);
}

TEST_CASE("vcan and vxcan are virtual and carry no bit timing", "[can_link_info]") {
  for (const char* kind : {"vcan", "vxcan"}) {
    const CanLinkInfo info = parsed(new_link(concat(
        {attribute(IFLA_IFNAME, text("vcan0")), attribute(IFLA_LINKINFO, attribute(IFLA_INFO_KIND, text(kind)))})));
    CHECK(info.kind == kind);
    CHECK(info.is_virtual());
    CHECK_FALSE(info.bitrate);
    CHECK_FALSE(info.state);
  }
}

TEST_CASE("IFLA_INFO_DATA of another kind is not read as CAN attributes", "[can_link_info]") {
  // A bond's data attribute 1 would be IFLA_CAN_BITTIMING's number.
  const CanLinkInfo info = parsed(new_link(attribute(
      IFLA_LINKINFO, concat({attribute(IFLA_INFO_KIND, text("bond")),
                             attribute(IFLA_INFO_DATA, attribute(IFLA_CAN_BITTIMING, bittiming(1'000'000)))}))));
  CHECK(info.kind == "bond");
  CHECK_FALSE(info.bitrate);
}

TEST_CASE("A link without IFLA_LINKINFO has no kind", "[can_link_info]") {
  const CanLinkInfo info = parsed(new_link(attribute(IFLA_IFNAME, text("eth0"))));
  CHECK(info.name == "eth0");
  CHECK(info.kind.empty());
}

TEST_CASE("The kernel's refusal comes back with its errno", "[can_link_info]") {
  Bytes message;
  nlmsghdr header{};
  header.nlmsg_len = NLMSG_HDRLEN + sizeof(nlmsgerr);
  header.nlmsg_type = NLMSG_ERROR;
  nlmsgerr error{};
  error.error = -ENODEV;
  append(message, &header, sizeof header);
  append(message, &error, sizeof error);
  const ParsedLinkInfo result = parse_link_reply(message);
  CHECK_FALSE(result.info);
  CHECK(result.error_number == ENODEV);
  CHECK(result.error.find(std::strerror(ENODEV)) != std::string::npos);
}

TEST_CASE("Truncated and overrunning messages are refused with what was wrong", "[can_link_info]") {
  const Bytes good = can_link("can0", attribute(IFLA_CAN_BITTIMING, bittiming(500'000)));
  CHECK(parsed(good).bitrate == 500'000u);

  SECTION("shorter than a netlink header") {
    const ParsedLinkInfo r = parse_link_reply(Bytes(good.begin(), good.begin() + 10));
    CHECK_FALSE(r.info);
    CHECK(r.error.find("shorter than a netlink header") != std::string::npos);
  }
  SECTION("cut short of the length its header claims") {
    const ParsedLinkInfo r = parse_link_reply(Bytes(good.begin(), good.end() - 8));
    CHECK_FALSE(r.info);
    CHECK(r.error.find("arrived") != std::string::npos);
  }
  SECTION("an attribute that runs past its container") {
    Bytes bad = new_link(attribute(IFLA_IFNAME, text("can0")));
    set_attribute_length(bad, NLMSG_HDRLEN + sizeof(ifinfomsg), 200);
    const ParsedLinkInfo r = parse_link_reply(bad);
    CHECK_FALSE(r.info);
    CHECK(r.error.find("claims 200 bytes") != std::string::npos);
  }
  SECTION("a nested attribute that runs past IFLA_INFO_DATA") {
    Bytes data = attribute(IFLA_CAN_STATE, u32(0));
    set_attribute_length(data, 0, 40);
    const ParsedLinkInfo r = parse_link_reply(can_link("can0", data));
    CHECK_FALSE(r.info);
    CHECK(r.error.find("IFLA_INFO_DATA") != std::string::npos);
  }
  SECTION("a message of another type") {
    Bytes other = good;
    nlmsghdr header{};
    std::memcpy(&header, other.data(), sizeof header);
    header.nlmsg_type = RTM_NEWADDR;
    std::memcpy(other.data(), &header, sizeof header);
    const ParsedLinkInfo r = parse_link_reply(other);
    CHECK_FALSE(r.info);
    CHECK(r.error.find("not RTM_NEWLINK") != std::string::npos);
  }
}
