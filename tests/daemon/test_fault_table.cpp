// SPDX-License-Identifier: Apache-2.0
// The README's fault table as the daemon keeps it: for each fault, latched with its cause still
// present, `open` lets go unless the fault is the joint link's own (nothing could carry the
// targets); once its cause is gone, `open` works under every one; close and turns never move
// before clear; and the table has a row for every fault, under its code and name.
#include "faults.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <string>

using namespace sdh::daemon;

namespace {

bool joint_links_own(Fault fault) { return fault == Fault::hand_link_timeout || fault == Fault::bus_off; }

}  // namespace

TEST_CASE("under each latched fault, open lets go while the joint link carries it, and nothing else moves") {
  for (const Fault fault : kAllFaults) {
    INFO(to_string(fault));
    FaultSet latched;
    latched.add(fault);
    const FaultSet cause_present = latched;
    const bool carries = joint_link_carries(LinkPhase::up, cause_present);
    CHECK(carries == !joint_links_own(fault));
    CHECK(may_move(latched, true, carries) == !joint_links_own(fault));
    CHECK_FALSE(may_move(latched, false, carries));
    // Its cause gone (readings again, the controller back on the bus), open works under it too.
    CHECK(may_move(latched, true, joint_link_carries(LinkPhase::up, FaultSet{})));
    CHECK_FALSE(may_move(latched, false, joint_link_carries(LinkPhase::up, FaultSet{})));
    // A joint link that is not up carries nothing.
    CHECK_FALSE(may_move(latched, true, joint_link_carries(LinkPhase::bringup, FaultSet{})));
  }
  CHECK(may_move(FaultSet{}, false, false));  // no fault: the core steps as it will
}

TEST_CASE("the README's fault table has a row for every fault, by its code and name") {
  std::ifstream file(SDH_SOURCE_DIR "/README.md");
  REQUIRE(file);
  std::stringstream text;
  text << file.rdbuf();
  for (const Fault fault : kAllFaults) {
    const std::string row = "| " + std::to_string(static_cast<int>(fault)) + " | `" + to_string(fault) + "` |";
    INFO(row);
    CHECK(text.str().find("\n" + row) != std::string::npos);
  }
}
