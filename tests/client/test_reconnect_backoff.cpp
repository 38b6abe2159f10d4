// SPDX-License-Identifier: Apache-2.0
// The interactive client's wait between attempts to reach the daemon.
#include "reconnect_backoff.hpp"

#include <catch2/catch.hpp>

using namespace sdh::client;
using Catch::Detail::Approx;

TEST_CASE("waits double from the first up to the ceiling, and start again after success", "[client][backoff]") {
  ReconnectBackoff b({.first_s = 0.1, .max_s = 0.5});
  CHECK(b.after_failure_s() == Approx(0.1));
  CHECK(b.after_failure_s() == Approx(0.2));
  CHECK(b.after_failure_s() == Approx(0.4));
  CHECK(b.after_failure_s() == Approx(0.5));
  CHECK(b.after_failure_s() == Approx(0.5));
  b.reset();
  CHECK(b.after_failure_s() == Approx(0.1));
}
