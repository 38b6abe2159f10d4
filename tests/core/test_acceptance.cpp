// SPDX-License-Identifier: Apache-2.0
// tests/acceptance.toml as the C++ judges read it: every limit it names is a refusal the core
// gives (a misspelt one would silently count as no limit), and its thresholds are sensible.
#include "sdh/acceptance.hpp"
#include "sdh/codes.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace sdh;

TEST_CASE("acceptance: every limit refusal named is one the core gives, once") {
  REQUIRE_FALSE(acceptance::kLimitRefusals.empty());
  for (const std::string_view name : acceptance::kLimitRefusals) {
    INFO(std::string(name));
    int matches = 0;
    // Refusal::slip is the last code (codes.hpp).
    for (int r = 0; r <= static_cast<int>(Refusal::slip); ++r) matches += name == to_string(static_cast<Refusal>(r));
    CHECK(matches == 1);
  }
  CHECK(acceptance::is_limit_refusal(to_string(Refusal::friction)));
  CHECK_FALSE(acceptance::is_limit_refusal(to_string(Refusal::slip)));
  CHECK_FALSE(acceptance::is_limit_refusal(to_string(Refusal::stale_input)));
}

TEST_CASE("acceptance: the thresholds are within their meaning") {
  CHECK(acceptance::kMaxEstimateErrorDeg > 0.0);
  CHECK(acceptance::kMinLimitDeg > 0.0);
  CHECK(acceptance::kMinForceInBand > 0.0);
  CHECK(acceptance::kMinForceInBand <= 1.0);
}
