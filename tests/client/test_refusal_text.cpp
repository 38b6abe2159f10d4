// SPDX-License-Identifier: Apache-2.0
// Refusals as the operator reads them: a limit reached, or why this press did not go.
#include "refusal_text.hpp"
#include "sdh/acceptance.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace sdh::client;

TEST_CASE("the four refusals at a limit read as limits, the others as refusals", "[client][ui]") {
  CHECK(refusal_text("friction") == "limit: friction cone");
  CHECK(refusal_text("joint_limit") == "limit: joint range");
  CHECK(refusal_text("unreachable") == "limit: finger workspace");
  CHECK(refusal_text("pad_edge") == "limit: pad edge");
  CHECK(refusal_text("slip") == "refused: slipped, waiting for a still grip");
  CHECK(refusal_text("stale_input") == "refused: readings too old");
  CHECK(refusal_text("a_newer_reason") == "refused: a_newer_reason");  // a daemon newer than the client
}

TEST_CASE("what reads as a limit is what every session judge counts as one (tests/acceptance.toml)", "[client][ui]") {
  for (const std::string_view name : sdh::acceptance::kLimitRefusals) {
    INFO(std::string(name));
    CHECK(refusal_text(name).starts_with("limit: "));
  }
  for (const char* name : {"not_grasped", "busy", "already_closing", "already_opening", "already_grasped",
                           "stale_input", "no_contact", "slip"}) {
    INFO(name);
    CHECK_FALSE(sdh::acceptance::is_limit_refusal(name));
    CHECK(refusal_text(name).starts_with("refused: "));
  }
}

TEST_CASE("an err 6 reply's message names its refusal after its last 'refused: '", "[client][ui]") {
  CHECK(refusal_of_message("cw 1 refused: friction") == "friction");
  CHECK(refusal_of_message("friction") == "friction");
  CHECK(refusal_of_message("") == "");
}
