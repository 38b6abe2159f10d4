// SPDX-License-Identifier: Apache-2.0
// The latched fault set and its names.
#include "faults.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <string>

using namespace sdh::daemon;

TEST_CASE("fault codes are stable") {
  CHECK(static_cast<int>(Fault::hand_link_timeout) == 1);
  CHECK(static_cast<int>(Fault::tactile_stale) == 2);
  CHECK(static_cast<int>(Fault::bus_off) == 3);
  CHECK(static_cast<int>(Fault::hand_error) == 4);
  CHECK(static_cast<int>(Fault::joint_limit) == 5);
  CHECK(static_cast<int>(Fault::joint_readings_implausible) == 6);
  CHECK(static_cast<int>(Fault::tactile_frames_implausible) == 7);
}

TEST_CASE("a fault set names its faults in code order") {
  FaultSet set;
  std::array<char, 128> buffer{};
  set.write_names(buffer);
  CHECK(std::string(buffer.data()) == "none");
  set.add(Fault::joint_limit);
  set.add(Fault::hand_link_timeout);
  CHECK(set.has(Fault::joint_limit));
  CHECK_FALSE(set.has(Fault::bus_off));
  set.write_names(buffer);
  CHECK(std::string(buffer.data()) == "hand_link_timeout,joint_limit");
  set.remove(Fault::hand_link_timeout);
  set.write_names(buffer);
  CHECK(std::string(buffer.data()) == "joint_limit");
}

TEST_CASE("fault names are cut to fit, never overrun") {
  FaultSet set;
  for (const Fault f : kAllFaults) set.add(f);
  std::array<char, 10> small{};
  const std::size_t n = set.write_names(small);
  CHECK(n == 9);
  CHECK(std::string(small.data()) == "hand_link");
}
