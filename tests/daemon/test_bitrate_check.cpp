// SPDX-License-Identifier: Apache-2.0
// The joint link's bitrate check on what the kernel may report about an interface: a virtual
// CAN, a controller at the hand's bitrate or another, one never configured, one off the bus.
#include "bitrate_check.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace sdh;
using namespace sdh::daemon;
using Action = BitrateVerdict::Action;

namespace {

LinkConfig joints(BitrateCheck check = BitrateCheck::refuse) {
  LinkConfig link;
  link.interface = "can0";
  link.bitrate_check = check;
  return link;
}

link::CanLinkInfo controller(std::optional<std::uint32_t> bitrate, std::uint32_t restart_ms = 100,
                             link::CanControllerState state = link::CanControllerState::error_active) {
  link::CanLinkInfo info;
  info.name = "can0";
  info.up = true;
  info.kind = "can";
  info.bitrate = bitrate;
  info.state = state;
  info.restart_ms = restart_ms;
  return info;
}

bool says(const BitrateVerdict& v, const std::string& text) { return v.message.find(text) != std::string::npos; }

}  // namespace

TEST_CASE("a controller at the hand's bitrate is accepted and described", "[bitrate]") {
  const BitrateVerdict v = judge_bitrate(controller(1'000'000), joints());
  CHECK(v.action == Action::accept);
  CHECK(v.message == "can0: CAN at 1000000 bit/s, error-active, restart-ms 100");
}

TEST_CASE("a virtual CAN has no bitrate and is accepted as such", "[bitrate]") {
  link::CanLinkInfo vcan;
  vcan.name = "can0";
  vcan.kind = "vcan";
  for (const BitrateCheck check : {BitrateCheck::refuse, BitrateCheck::warn}) {
    const BitrateVerdict v = judge_bitrate(vcan, joints(check));
    CHECK(v.action == Action::accept);
    CHECK(v.message == "can0: virtual CAN (vcan), no bitrate to check");
  }
}

TEST_CASE("another bitrate is refused or warned about as bitrate_check says, with the fix", "[bitrate]") {
  const BitrateVerdict refused = judge_bitrate(controller(500'000), joints(BitrateCheck::refuse));
  CHECK(refused.action == Action::refuse);
  CHECK(says(refused, "can0 runs at 500000 bit/s; the hand runs at 1000000 bit/s (links.joints.bitrate)"));
  CHECK(says(refused,
             "`sudo ip link set can0 down && sudo ip link set can0 type can bitrate 1000000 restart-ms 100 "
             "&& sudo ip link set can0 up`"));
  CHECK(says(refused, "the joint link stays closed"));

  const BitrateVerdict warned = judge_bitrate(controller(500'000), joints(BitrateCheck::warn));
  CHECK(warned.action == Action::warn);
  CHECK(says(warned, "can0 runs at 500000 bit/s"));
  CHECK(says(warned, "starting anyway"));

  CHECK(judge_bitrate(controller(500'000), joints(BitrateCheck::off)).action == Action::accept);
}

TEST_CASE("a hand set to another bitrate is matched against that one", "[bitrate]") {
  LinkConfig link = joints();
  link.bitrate = 500'000;
  CHECK(judge_bitrate(controller(500'000), link).action == Action::accept);
  const BitrateVerdict v = judge_bitrate(controller(1'000'000), link);
  CHECK(v.action == Action::refuse);
  CHECK(says(v, "the hand runs at 500000 bit/s"));
  CHECK(says(v, "type can bitrate 500000"));
}

TEST_CASE("a controller whose bitrate was never set, or a link that is no controller, is a mismatch", "[bitrate]") {
  const BitrateVerdict unset = judge_bitrate(controller(std::nullopt), joints());
  CHECK(unset.action == Action::refuse);
  CHECK(says(unset, "can0 reports no bitrate: it was never set"));

  link::CanLinkInfo other;
  other.kind = "dummy";
  const BitrateVerdict v = judge_bitrate(other, joints(BitrateCheck::warn));
  CHECK(v.action == Action::warn);
  CHECK(says(v, "kind \"dummy\""));
}

TEST_CASE("a controller that would stay off the bus after a bus-off is accepted with a warning", "[bitrate]") {
  const BitrateVerdict no_restart = judge_bitrate(controller(1'000'000, 0), joints());
  CHECK(no_restart.action == Action::warn);
  CHECK(says(no_restart, "stays off until restarted by hand"));

  const BitrateVerdict off_bus = judge_bitrate(controller(1'000'000, 0, link::CanControllerState::bus_off), joints());
  CHECK(off_bus.action == Action::warn);
  CHECK(says(off_bus, "bus-off"));
  CHECK(says(off_bus, "`sudo ip link set can0 type can restart`"));

  const BitrateVerdict restarting =
      judge_bitrate(controller(1'000'000, 100, link::CanControllerState::bus_off), joints());
  CHECK(restarting.action == Action::warn);
  CHECK(says(restarting, "restarts by itself"));
}

TEST_CASE("links not on CAN, and bitrate_check = off, are not asked about", "[bitrate]") {
  LinkConfig tcp = joints();
  tcp.transport = Transport::tcp;
  tcp.interface = "no-such-interface";
  CHECK(check_joint_interface(tcp).action == Action::accept);
  LinkConfig off = joints(BitrateCheck::off);
  off.interface = "no-such-interface";
  CHECK(check_joint_interface(off).action == Action::accept);
}

TEST_CASE("the kernel is asked over rtnetlink: lo is no CAN controller, a missing interface is named", "[bitrate]") {
  // Any Linux kernel answers these, with CAN or without.
  LinkConfig lo = joints(BitrateCheck::warn);
  lo.interface = "lo";
  const BitrateVerdict v = check_joint_interface(lo);
  CHECK(v.action == Action::warn);
  CHECK(says(v, "lo is a link of no kind, not a CAN controller"));

  LinkConfig missing = joints();
  missing.interface = "sdh-nosuch0";
  const BitrateVerdict gone = check_joint_interface(missing);
  CHECK(gone.action == Action::refuse);
  CHECK(says(gone, "CAN interface sdh-nosuch0: the kernel refused the request: No such device"));
}
