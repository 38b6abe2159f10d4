// SPDX-License-Identifier: Apache-2.0
// The daemon's configured limits read from its status --json reply.
#include "daemon_limits.hpp"

#include <catch2/catch.hpp>

using namespace sdh::client;

TEST_CASE("the limits of a status --json reply", "[client][limits]") {
  const auto limits = parse_daemon_limits(
      "{\"tick\":3,\"limits\":{\"turn_step_deg\":0.5,\"friction_coefficient\":0.3,\"max_squeeze_mm\":4,"
      "\"max_grip_force_n\":7.5,\"max_input_age_s\":0.1,\"max_queued_steps\":20},\"resumed_grasp\":false}");
  REQUIRE(limits);
  CHECK(limits->turn_step_deg == 0.5);
  CHECK(limits->friction_coefficient == 0.3);
  CHECK(limits->max_squeeze_mm == 4.0);
  CHECK(limits->max_grip_force_n == 7.5);
  CHECK(limits->max_input_age_s == 0.1);
  CHECK(limits->max_queued_steps == 20u);
}

TEST_CASE("no limits from an older daemon or a garbled reply, and a wrong limit stays unknown", "[client][limits]") {
  CHECK_FALSE(parse_daemon_limits("{\"tick\":3}"));
  CHECK_FALSE(parse_daemon_limits("{\"limits\":[1,2]}"));
  CHECK_FALSE(parse_daemon_limits("state=init"));
  const auto partial = parse_daemon_limits("{\"limits\":{\"turn_step_deg\":\"wide\",\"max_queued_steps\":-1}}");
  REQUIRE(partial);
  CHECK_FALSE(partial->turn_step_deg);
  CHECK_FALSE(partial->max_queued_steps);
}
