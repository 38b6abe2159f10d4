// SPDX-License-Identifier: Apache-2.0
#pragma once
// The lockstep rig (tests/support/lockstep) for Catch tests: scenarios by their shipped name, a
// request that fails the test when no reply comes, and tactile frames the test sends itself.

#include "lockstep_rig.hpp"

#include "sdh/link/dsacon_codes.hpp"
#include "sdh/link/dsacon_frame.hpp"
#include "sdh/link/dsacon_packet.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cstdint>
#include <span>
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

  /// Sends a frame of what the pads feel now, stamped `timestamp_ms`, as the tactile controller
  /// would: with tactile_silent set, the test speaks for it.
  void send_tactile_frame(std::uint32_t timestamp_ms) {
    std::array<std::uint8_t, 2048> payload{};
    std::array<std::uint8_t, 2048> packet{};
    const std::size_t payload_size =
        dsacon::encode_frame(timestamp_ms, tactile.latest_texels(), dsacon::FrameEncoding::raw, payload);
    const std::size_t size = dsacon::encode_packet(dsacon::command_byte(dsacon::Command::full_frame),
                                                   std::span(payload).first(payload_size), packet);
    REQUIRE(size > 0);
    REQUIRE(tactile_pipe.hand().send(std::span(packet).first(size)) == size);
  }

  /// Sends a request as the socket thread would, and steps until its reply arrives.
  OperatorReply request(Verb verb, int steps = 1) {
    const std::optional<OperatorReply> reply = LockstepRig::request(verb, steps);
    REQUIRE(reply);
    return *reply;
  }
};

}  // namespace daemon_test
