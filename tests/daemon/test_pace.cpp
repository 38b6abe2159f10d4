// SPDX-License-Identifier: Apache-2.0
// A turn step followed through its stages by the pace tracker.
#include "pace.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace sdh;
using namespace sdh::daemon;

namespace {

PaceInputs at(double now_s) {
  PaceInputs in;
  in.now_s = now_s;
  in.in_grasp = true;
  return in;
}

}  // namespace

TEST_CASE("a turn step's stages, each at its first sign", "[pace]") {
  PaceTracker tracker;
  PaceInputs in = at(1.00);
  in.targets.set = in.targets.sent = in.targets.moved = 3;  // force adjustments before
  in.frame_s = 0.98;
  tracker.update(in);
  CHECK(tracker.latest().step == 0);  // no step yet: nothing to follow

  in.turn_taken = true;  // the press reaches the core
  tracker.update(in);
  CHECK(tracker.latest().step == 1);
  CHECK(tracker.latest().taken_s == 1.00);
  CHECK(std::isnan(tracker.latest().planned_s));

  in = at(1.01);  // planned: its targets are generation 4
  in.event = Event::turn_started;
  in.in_grasp = false;
  in.targets.set = 4;
  in.targets.sent = in.targets.moved = 3;
  in.frame_s = 0.98;
  tracker.update(in);
  CHECK(tracker.latest().planned_s == 1.01);
  CHECK(std::isnan(tracker.latest().sent_s));

  in.now_s = 1.02;
  in.event = Event::none;
  in.targets.sent = 4;
  in.targets.sent_s = 1.015;
  tracker.update(in);
  CHECK(tracker.latest().sent_s == 1.015);
  CHECK(std::isnan(tracker.latest().answered_s));

  in.now_s = 1.03;
  in.targets.moved = 4;
  in.targets.moved_s = 1.027;
  in.targets.move_end_s = 1.052;
  in.frame_s = 1.031;  // a frame during the move is not the one after it
  tracker.update(in);
  CHECK(tracker.latest().answered_s == 1.027);
  CHECK(tracker.latest().move_end_s == 1.052);
  CHECK(std::isnan(tracker.latest().frame_s));

  in.now_s = 1.07;
  in.frame_s = 1.064;
  tracker.update(in);
  CHECK(tracker.latest().frame_s == 1.064);
  CHECK(std::isnan(tracker.latest().ready_s));

  in.now_s = 1.20;
  in.frame_s = 1.097;  // a later frame changes nothing
  in.in_grasp = true;
  in.event = Event::move_done;
  tracker.update(in);
  CHECK(tracker.latest().frame_s == 1.064);
  CHECK(tracker.latest().ready_s == 1.20);
  CHECK_FALSE(tracker.latest().refused);

  in.now_s = 1.21;  // the next step starts afresh
  in.event = Event::none;
  in.turn_taken = true;
  tracker.update(in);
  CHECK(tracker.latest().step == 2);
  CHECK(tracker.latest().taken_s == 1.21);
  CHECK(std::isnan(tracker.latest().sent_s));
  CHECK(std::isnan(tracker.latest().ready_s));
}

TEST_CASE("a refused step is planned and ready at once, with nothing sent", "[pace]") {
  PaceTracker tracker;
  PaceInputs in = at(2.0);
  in.turn_taken = true;
  in.in_grasp = false;
  tracker.update(in);
  in = at(2.01);
  in.event = Event::turn_refused;
  in.targets.set = 5;  // a force adjustment with the refusal is not the step's
  tracker.update(in);
  in = at(2.02);
  in.targets.set = in.targets.sent = in.targets.moved = 5;
  in.targets.sent_s = in.targets.moved_s = 2.015;
  tracker.update(in);
  CHECK(tracker.latest().refused);
  CHECK(tracker.latest().planned_s == 2.01);
  CHECK(tracker.latest().ready_s == 2.01);
  CHECK(std::isnan(tracker.latest().sent_s));
  CHECK(std::isnan(tracker.latest().answered_s));
}

TEST_CASE("targets replaced in the mailbox before they went out are sent with the newer ones", "[pace]") {
  PaceTracker tracker;
  PaceInputs in = at(3.0);
  in.turn_taken = true;
  tracker.update(in);
  in = at(3.01);
  in.event = Event::turn_started;
  in.in_grasp = false;
  in.targets.set = 2;
  tracker.update(in);
  in.event = Event::none;
  in.now_s = 3.03;
  in.targets.set = 3;  // replaced before the link sent generation 2
  in.targets.sent = 3;
  in.targets.sent_s = 3.025;
  tracker.update(in);
  CHECK(tracker.latest().sent_s == 3.025);
}
