// SPDX-License-Identifier: Apache-2.0
#pragma once
// The lockstep rig (tests/support/lockstep) for Catch tests: scenarios by their shipped name, and
// a request that fails the test when no reply comes.

#include "lockstep_rig.hpp"

#include <catch2/catch.hpp>

#include <string>

namespace daemon_test {

using namespace sdh;
using namespace sdh::daemon;

inline sim::Scenario scenario(const std::string& name) {
  return sim::load_scenario(std::string(SDH_SIM_SCENARIO_DIR) + "/" + name + ".toml");
}

struct ControlRig : lockstep::LockstepRig {
  explicit ControlRig(const std::string& scenario_name, DaemonConfig daemon_config = {},
                      const sim::Sdh2ServerConfig& firmware = {})
      : LockstepRig(scenario(scenario_name), daemon_config, firmware) {}

  /// Sends a request as the socket thread would, and steps until its reply arrives.
  OperatorReply request(Verb verb, int steps = 1) {
    const std::optional<OperatorReply> reply = LockstepRig::request(verb, steps);
    REQUIRE(reply);
    return *reply;
  }
};

}  // namespace daemon_test
