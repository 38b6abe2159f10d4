// SPDX-License-Identifier: Apache-2.0
// JointReadingGate on made-up readings: what a still hand, a move and damaged replies look like.
#include "joint_reading_gate.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace sdh;
using namespace sdh::daemon;

namespace {

SdhAxesDeg hand_at(double finger_deg) {
  SdhAxesDeg a{};
  a.fill(finger_deg);
  a[0] = 90.0;  // the base, opposed
  return a;
}

/// A gate that has believed one reading of the hand at 10°.
JointReadingGate started() {
  JointReadingGate gate;
  gate.take(hand_at(10.0), 0.0, {});
  return gate;
}

}  // namespace

TEST_CASE("readings of a still hand are believed, and one damaged beyond a twentieth of a degree is not") {
  JointReadingGate gate = started();
  CHECK(gate.take(hand_at(10.01), 0.006, {}));
  SdhAxesDeg damaged = hand_at(10.0);
  damaged[3] = 10.3;
  CHECK_FALSE(gate.take(damaged, 0.012, {}));
  REQUIRE(gate.last_rejection());
  CHECK(gate.last_rejection()->axis == 3);
  CHECK(gate.last_rejection()->kind == RejectedReading::Kind::too_fast);
  // The next good reading agrees with the last believed: damage costs one reading.
  CHECK(gate.take(hand_at(10.0), 0.018, {}));
  CHECK(gate.rejected() == 1);
}

TEST_CASE("a reading with a value no float of the hand's can be is never believed") {
  JointReadingGate gate = started();
  SdhAxesDeg nan = hand_at(10.0);
  nan[2] = NAN;
  CHECK_FALSE(gate.take(nan, 0.01, {}));
  SdhAxesDeg huge = hand_at(10.0);
  huge[5] = 2.3e20;
  CHECK_FALSE(gate.take(huge, 0.02, {}));
}

TEST_CASE("during a move a reading is believed on its way to the targets, at the move's speed") {
  JointReadingGate gate = started();
  const SdhAxesDeg from = hand_at(10.0), to = hand_at(12.0);
  JointReadingGate::Motion motion{hand_at(60.0), &from, &to};
  CHECK(gate.take(hand_at(10.5), 0.006, motion));
  CHECK(gate.take(hand_at(11.2), 0.016, motion));
  // Past the targets by more than the tolerance: off the way of the move.
  CHECK_FALSE(gate.take(hand_at(12.5), 0.026, motion));
  CHECK(gate.last_rejection()->kind == RejectedReading::Kind::off_course);
  // Faster than 60 °/s could carry it (from the last believed, 11.2° at 0.016 s).
  JointReadingGate fast = started();
  CHECK_FALSE(fast.take(hand_at(11.9), 0.001, JointReadingGate::Motion{hand_at(10.0), &from, &to}));
}

TEST_CASE("a finger pressed on the object moves no further than its targets since the last believed reading") {
  // The grip's correction moves the targets 0.1° while the finger sits 1.5° short of them.
  JointReadingGate gate = started();
  const SdhAxesDeg from = hand_at(11.5), to = hand_at(11.6);
  JointReadingGate::Motion motion{hand_at(60.0), &from, &to};
  CHECK(gate.take(hand_at(10.08), 0.01, motion));
  CHECK_FALSE(gate.take(hand_at(11.0), 0.02, motion));  // on the way, but the targets did not move that far
}

TEST_CASE("two readings in a row that agree are believed, wherever the hand went meanwhile") {
  // After a gap (a reconnect, a move the gate did not follow) the hand is somewhere else.
  JointReadingGate gate = started();
  CHECK_FALSE(gate.take(hand_at(20.0), 1.0, {}));
  CHECK(gate.take(hand_at(20.0), 1.006, {}));
  CHECK(gate.take(hand_at(20.01), 1.012, {}));
}

TEST_CASE("two readings in a row that agree are not believed beyond the hand's reach of the last believed") {
  // Two replies damaged alike: a still hand at 10° read twice at 21° on one axis, 6 ms apart.
  JointReadingGate::Motion still;
  still.limit_speed_deg_s = hand_at(200.0);
  JointReadingGate gate = started();
  SdhAxesDeg shifted = hand_at(10.0);
  shifted[6] = 21.0;
  CHECK_FALSE(gate.take(shifted, 0.006, still));
  // 1.25 × 200 °/s over 12 ms and the 10 ms of jitter: 5.5°, not 11°.
  CHECK_FALSE(gate.take(shifted, 0.012, still));
  REQUIRE(gate.last_rejection());
  CHECK(gate.last_rejection()->axis == 6);
  CHECK(gate.take(hand_at(10.0), 0.018, still));
  // Where the hand can have gone since, two in a row are believed as before.
  CHECK_FALSE(gate.take(shifted, 1.0, still));
  CHECK(gate.take(shifted, 1.006, still));
}

TEST_CASE("the share rejected counts over the last 64 readings, from the 64th on") {
  JointReadingGate gate = started();
  SdhAxesDeg damaged = hand_at(10.0);
  damaged[1] = 50.0;
  double t = 0.0;
  for (int i = 0; i < 40; ++i) {
    gate.take(i % 2 == 0 ? damaged : hand_at(10.0), t += 0.006, {});
  }
  CHECK(gate.rejected_in_window() == 0);  // not 64 readings yet
  for (int i = 0; i < 24; ++i) gate.take(damaged, t += 0.006, {});
  // 20 damaged of the first 40 (the good ones between agree with the last believed), then 24
  // damaged in a row, each agreeing with the one before it after the first two.
  CHECK(gate.rejected_in_window() > 0);
  CHECK(gate.rejected_in_window() < kRejectionWindow);
}
