// SPDX-License-Identifier: Apache-2.0
// What opening a CAN socket says when it cannot: a kernel without CAN apart from an interface
// that is not there, and for a real controller's name the bring-up to check, not the tests.
#include "sdh/link/can_socket.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <string>

using namespace sdh::link;

namespace {

bool says(const std::string& message, const std::string& part) {
  INFO(message);
  return message.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("a missing real CAN interface points at the adapter, its driver and the bring-up") {
  const std::string message = can_interface_missing_message("can0", ENODEV);
  CHECK(message.rfind(std::string("CAN interface can0 does not exist (") + std::strerror(ENODEV) + ")", 0) == 0);
  CHECK(says(message, "CAN adapter is plugged in and its driver loaded"));
  CHECK(says(message, "`ip link show`"));
  CHECK(says(message, "/usr/lib/systemd/network/80-sdh-teleop-can0.network"));
  CHECK(says(message, "`networkctl status can0`"));
  CHECK(says(message, "the README's Bring-up checklist"));
  CHECK_FALSE(says(message, "vcan"));
  CHECK_FALSE(says(message, "tests/"));
}

TEST_CASE("a missing vcan interface says how to make it") {
  const std::string message = can_interface_missing_message("vcan3", ENODEV);
  CHECK(message.rfind("CAN interface vcan3 does not exist (", 0) == 0);
  CHECK(says(message, "`sudo modprobe vcan && sudo ip link add dev vcan3 type vcan && sudo ip link set up vcan3`"));
  CHECK_FALSE(says(message, "tests/"));
}

TEST_CASE("a kernel without CAN is told apart from a missing interface") {
  const std::string message = can_socket_refused_message("can0", EAFNOSUPPORT);
  CHECK(message.rfind("CAN interface can0: this kernel has no CAN support (", 0) == 0);
  CHECK(says(message, "`sudo modprobe -a can_raw`"));
  CHECK(says(message, "cannot reach a CAN bus at all"));
  CHECK(says(message, "the README's Bring-up checklist"));
  CHECK_FALSE(says(message, "does not exist"));
  CHECK_FALSE(says(message, "tests/"));
  CHECK(says(can_socket_refused_message("vcan0", EAFNOSUPPORT), "`sudo modprobe -a can_raw vcan`"));
  // Any other refusal is the system's reason as it is.
  CHECK(can_socket_refused_message("can0", EMFILE) ==
        std::string("CAN interface can0: cannot open a raw CAN socket: ") + std::strerror(EMFILE));
}

TEST_CASE("opening an interface that is not there says one of the two, whatever this kernel has") {
  const std::array<std::uint32_t, 1> ids{0x02B};
  const auto opened = CanSocket::open("sdh-nosuch0", ids);
  REQUIRE_FALSE(opened.socket);
  CHECK((opened.error == can_socket_refused_message("sdh-nosuch0", EAFNOSUPPORT) ||
         opened.error == can_interface_missing_message("sdh-nosuch0", ENODEV)));
}
