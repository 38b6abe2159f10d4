// SPDX-License-Identifier: Apache-2.0
// The error frames of a bus fault window: which are due when, and a refused one due again.
#include "sdh/sim/can_error_window.hpp"

#include <catch2/catch.hpp>

#include <vector>

using namespace sdh::sim;

namespace {

/// Polls every millisecond from 0 to `end_s`, "writing" each due frame; returns them with the
/// times they were written.
struct Written {
  std::vector<CanErrorKind> kinds;
  std::vector<double> at_s;
};
Written run(CanErrorWindow& window, double end_s) {
  Written w;
  for (int tick = 0; tick <= static_cast<int>(end_s * 1000.0); ++tick) {
    const double now_s = tick * 0.001;
    if (const auto kind = window.due(now_s)) {
      w.kinds.push_back(*kind);
      w.at_s.push_back(now_s);
      window.sent();
    }
  }
  return w;
}

}  // namespace

TEST_CASE("An error-passive window passes warning on the way in and ends error active") {
  CanErrorWindow window(CanErrorKind::passive, {1.0, 2.0});
  const Written w = run(window, 3.0);
  CHECK(w.kinds == std::vector{CanErrorKind::warning, CanErrorKind::passive, CanErrorKind::active});
  REQUIRE(w.at_s.size() == 3);
  CHECK(w.at_s[0] == Catch::Detail::Approx(1.0));
  CHECK(w.at_s[1] == Catch::Detail::Approx(1.001));  // one frame per poll
  CHECK(w.at_s[2] == Catch::Detail::Approx(2.0));
  CHECK(window.done());
}

TEST_CASE("A bus-off window climbs through warning and passive and ends restarted") {
  CanErrorWindow window(CanErrorKind::bus_off, {0.5, 0.8});
  const Written w = run(window, 1.0);
  CHECK(w.kinds ==
        std::vector{CanErrorKind::warning, CanErrorKind::passive, CanErrorKind::bus_off, CanErrorKind::restarted});
  REQUIRE(w.at_s.size() == 4);
  CHECK(w.at_s[3] == Catch::Detail::Approx(0.8));
}

TEST_CASE("A warning window is one frame in and one out") {
  CanErrorWindow window(CanErrorKind::warning, {0.2, 0.4});
  CHECK_FALSE(window.due(0.199));
  const Written w = run(window, 1.0);
  CHECK(w.kinds == std::vector{CanErrorKind::warning, CanErrorKind::active});
}

TEST_CASE("An error frame not marked sent stays due") {
  CanErrorWindow window(CanErrorKind::warning, {0.2, 0.4});
  CHECK(window.due(0.2) == CanErrorKind::warning);
  CHECK(window.due(0.3) == CanErrorKind::warning);  // the kernel refused it: tried again
  window.sent();
  CHECK_FALSE(window.due(0.3));
  CHECK_FALSE(window.done());
  // Late polls still write the frames in order, the way out last.
  CHECK(window.due(5.0) == CanErrorKind::active);
}

TEST_CASE("A window that enters no fault state, or is empty, writes nothing") {
  for (CanErrorKind kind : {CanErrorKind::active, CanErrorKind::restarted}) {
    CanErrorWindow window(kind, {0.1, 0.2});
    CHECK(run(window, 1.0).kinds.empty());
    CHECK(window.done());
  }
  CanErrorWindow empty(CanErrorKind::bus_off, {0.3, 0.3});
  CHECK(run(empty, 1.0).kinds.empty());
}
