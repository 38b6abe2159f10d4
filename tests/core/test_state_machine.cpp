// SPDX-License-Identifier: Apache-2.0
// The state machine of Fig. 2 and what the paper leaves open: every (state, command) pair, the
// events, refusals with reasons, force regulation, loss of the object, bad and stale input.
#include "rig.hpp"

#include "sdh/strategy.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>

using namespace sdh;
using namespace sdh::test;
using Catch::Detail::Approx;

namespace {

/// Puts a fresh rig into `state` by the operator's own commands.
void drive_to(Rig& rig, State state) {
  switch (state) {
    case State::init: break;
    case State::close: rig.step(Command::close); break;
    case State::open: rig.step(Command::open); break;
    case State::grasp: rig.grasp(); break;
    case State::turn_cw:
      rig.grasp();
      rig.step(Command::turn_cw);
      break;
    case State::turn_ccw:
      rig.grasp();
      rig.step(Command::turn_ccw);
      break;
    case State::move:
      rig.grasp();
      rig.step(Command::turn_cw);
      rig.step();
      break;
  }
  REQUIRE(rig.core.state() == state);
}

struct Expected {
  State state;
  Command command;
  State next;
  Refusal refusal;
};

}  // namespace

TEST_CASE("every (state, command) pair has a defined outcome", "[state_machine]") {
  using S = State;
  using C = Command;
  using R = Refusal;
  const Expected table[] = {
      {S::init, C::none, S::init, R::none},
      {S::init, C::close, S::close, R::none},
      {S::init, C::open, S::open, R::none},
      {S::init, C::turn_cw, S::init, R::not_grasped},
      {S::init, C::turn_ccw, S::init, R::not_grasped},
      {S::close, C::none, S::close, R::none},
      {S::close, C::close, S::close, R::already_closing},
      {S::close, C::open, S::open, R::none},
      {S::close, C::turn_cw, S::close, R::not_grasped},
      {S::close, C::turn_ccw, S::close, R::not_grasped},
      {S::open, C::none, S::open, R::none},
      {S::open, C::close, S::close, R::none},
      {S::open, C::open, S::open, R::already_opening},
      {S::open, C::turn_cw, S::open, R::not_grasped},
      {S::open, C::turn_ccw, S::open, R::not_grasped},
      {S::grasp, C::none, S::grasp, R::none},
      {S::grasp, C::close, S::grasp, R::already_grasped},
      {S::grasp, C::open, S::open, R::none},
      {S::grasp, C::turn_cw, S::turn_cw, R::none},
      {S::grasp, C::turn_ccw, S::turn_ccw, R::none},
      // A turn state computes its step whatever else arrives, except open, which wins.
      {S::turn_cw, C::none, S::move, R::none},
      {S::turn_cw, C::close, S::move, R::busy},
      {S::turn_cw, C::open, S::open, R::none},
      {S::turn_cw, C::turn_cw, S::move, R::busy},
      {S::turn_cw, C::turn_ccw, S::move, R::busy},
      {S::turn_ccw, C::none, S::move, R::none},
      {S::turn_ccw, C::close, S::move, R::busy},
      {S::turn_ccw, C::open, S::open, R::none},
      {S::turn_ccw, C::turn_cw, S::move, R::busy},
      {S::turn_ccw, C::turn_ccw, S::move, R::busy},
      {S::move, C::none, S::move, R::none},
      {S::move, C::close, S::move, R::busy},
      {S::move, C::open, S::open, R::none},
      {S::move, C::turn_cw, S::move, R::busy},
      {S::move, C::turn_ccw, S::move, R::busy},
  };
  static_assert(std::size(table) == 7 * 5);
  for (const Expected& e : table) {
    Rig rig;
    drive_to(rig, e.state);
    // The move state would settle with joints that never change; make them move a little.
    if (e.state == State::move) rig.in.joints[0].proximal_rad += 0.01;
    const Outputs out = rig.step(e.command);
    INFO(to_string(e.state) << " + " << to_string(e.command));
    CHECK(out.state == e.next);
    CHECK(out.refusal == e.refusal);
    CHECK(out.command == e.command);
  }
}

TEST_CASE("closing on nothing ends at the closed pose, reports it and reopens", "[state_machine]") {
  Rig rig;
  rig.step(Command::close);
  Outputs out;
  int steps = 0;
  // The fingers follow their targets: nothing is in the way.
  do {
    rig.in.joints = rig.last.targets;
    out = rig.step();
  } while (out.state == State::close && ++steps < 10000);
  CHECK(out.event == Event::nothing_grasped);
  CHECK(out.state == State::open);
  CHECK(out.targets_changed);
  CHECK(out.targets[0].proximal_rad == rig.config.params.open_pose.proximal_rad);
  // It closed at the configured speed: 7° of travel on both joints at 20°/s.
  CHECK(steps * 0.01 == Approx(7.0 / 20.0).margin(0.03));
  rig.in.joints = out.targets;
  out = rig.step();
  CHECK(out.event == Event::opened);
  CHECK(out.state == State::init);
}

TEST_CASE("closing that never gets anywhere times out and reopens", "[state_machine]") {
  Rig rig;
  rig.step(Command::close);
  const Outputs out = rig.run_for(rig.config.params.close_timeout_s + 0.02);
  CHECK(rig.core.state() == State::open);
  // The timeout was reported on the step it happened.
  Rig again;
  again.step(Command::close);
  again.run_for(again.config.params.close_timeout_s - 0.05);
  Event seen = Event::none;
  for (int i = 0; i < 10 && seen == Event::none; ++i) seen = again.step().event;
  CHECK(seen == Event::close_timeout);
  CHECK(out.state == State::open);
}

TEST_CASE("closing moves the targets towards the closed pose at the configured speed", "[state_machine]") {
  Rig rig;
  rig.step(Command::close);
  const double start = rig.last.targets[0].proximal_rad;
  rig.step(Command::none, 0.04);
  const double step = rig.last.targets[0].proximal_rad - start;
  CHECK(rig.last.targets_changed);
  CHECK(step == Approx(rig.config.params.close_speed_rad_s * 0.04).margin(1e-12));
  // Both joints of a finger arrive at the closed pose together.
  const FingerJoints c = rig.config.params.closed_pose;
  const FingerJoints t = rig.last.targets[0];
  CHECK((t.distal_rad - deg_to_rad(5.0)) / (c.distal_rad - deg_to_rad(5.0)) ==
        Approx((t.proximal_rad - deg_to_rad(5.0)) / (c.proximal_rad - deg_to_rad(5.0))));
}

TEST_CASE("closing targets advance only while the pads lead the measured ones by less than close_lead_mm",
          "[state_machine]") {
  // The fingers stand still (blocked by an object whose touch no tactile frame reports yet):
  // however long that lasts, the targets stop within one step past the lead.
  Rig rig;
  rig.step(Command::close);
  const HandGeometry& hand = rig.config.hand;
  const Vec2 middle = pad_point(hand.tip_pad, 0.5 * hand.tip_pad.surface_length_mm()).position_mm;
  const auto lead_mm = [&](int f) {
    return (tip_point_to_world(forward_pose(hand, f, rig.last.targets[f]), middle) -
            tip_point_to_world(forward_pose(hand, f, rig.in.joints[f]), middle))
        .norm();
  };
  rig.run_for(2.0);
  REQUIRE(rig.core.state() == State::close);
  for (int f = 0; f < kFingers; ++f) {
    CHECK(lead_mm(f) >= rig.config.params.close_lead_mm);
    CHECK(lead_mm(f) < rig.config.params.close_lead_mm + 1.0);  // 20°/s for 10 ms is well under 1 mm
  }
  // Readings that lag behind the fingers never pull the targets back.
  const OpposedJoints held = rig.last.targets;
  rig.in.joints = symmetric(0.0, 10.0);
  rig.step();
  CHECK(rig.last.targets[0].proximal_rad == held[0].proximal_rad);
  // Once the fingers have caught up, the targets move on.
  rig.in.joints = held;
  rig.step();
  CHECK(rig.last.targets[0].proximal_rad > held[0].proximal_rad);
}

TEST_CASE("S_F: the grasp needs both pads and a mean force above F_d", "[state_machine]") {
  Rig rig;
  rig.step(Command::close);
  rig.in.contacts = {pad_contact(5.0), Contact{}};
  CHECK(rig.step().state == State::close);
  rig.touch(1.99);
  CHECK(rig.step().state == State::close);
  rig.touch(2.01);
  const Outputs out = rig.step();
  CHECK(out.state == State::grasp);
  CHECK(out.event == Event::grasped);
  CHECK(out.force_signal);
  CHECK(out.grasp_established);
  CHECK(out.orientation_rad == 0.0);
}

TEST_CASE("closing is guarded per finger: a finger that feels F_d stops", "[state_machine]") {
  Rig rig;
  rig.step(Command::close);
  rig.in.contacts = {pad_contact(2.5), Contact{}};
  const OpposedJoints before = rig.last.targets;
  rig.step();
  CHECK(rig.last.targets[0].proximal_rad == before[0].proximal_rad);
  CHECK(rig.last.targets[1].proximal_rad > before[1].proximal_rad);
}

TEST_CASE("closing ends only when both pads are pressed, not when the mean alone exceeds F_d", "[state_machine]") {
  Rig rig;
  rig.step(Command::close);
  // 5.7 N and 1.0 N: a mean of 3.35 N, above F_d, but one pad only grazes the object (pressed on
  // the other finger by whoever hands it over, on the emulator; let go, it turned 7°).
  rig.in.contacts = {pad_contact(5.7), pad_contact(1.0)};
  const OpposedJoints before = rig.last.targets;
  rig.step();
  CHECK(rig.last.state == State::close);
  CHECK(rig.last.event == Event::none);
  CHECK(rig.last.targets[1].proximal_rad > before[1].proximal_rad);  // the grazing finger closes on
  CHECK(rig.last.targets[0].proximal_rad == before[0].proximal_rad);
  rig.in.contacts = {pad_contact(5.7), pad_contact(1.6)};  // both above F_min = 1.5 N
  rig.step();
  CHECK(rig.last.state == State::grasp);
  CHECK(rig.last.event == Event::grasped);
}

TEST_CASE("a turn moves the contacts by one step on the circle", "[state_machine]") {
  for (const Command dir : {Command::turn_cw, Command::turn_ccw}) {
    Rig rig;
    rig.grasp(2.2);  // in band: the distance is kept
    const Outputs held = rig.last;
    rig.step(dir);
    const Outputs out = rig.step();
    REQUIRE(out.state == State::move);
    CHECK(out.event == Event::turn_started);
    CHECK(out.targets_changed);
    REQUIRE(out.planned_friction);
    CHECK(out.planned_friction->holds);
    const VirtualLink link = virtual_link(pad_point(rig.config.hand.tip_pad, 20.0).position_mm);
    const Vec2 p1 = forward_contact(rig.config.hand, 0, out.targets[0], link);
    const Vec2 p2 = forward_contact(rig.config.hand, 1, out.targets[1], link);
    const double sign = dir == Command::turn_cw ? -1.0 : 1.0;
    const auto& p = held.contact_points_mm;
    CHECK(segment_angle(p1, p2) - segment_angle(p[0], p[1]) == Approx(sign * deg_to_rad(0.25)).margin(1e-12));
    CHECK((p2 - p1).norm() == Approx(held.contact_distance_mm - out.squeeze_mm).margin(1e-9));
    CHECK(((p1 + p2) / 2 - (p[0] + p[1]) / 2).norm() < 1e-9);
  }
}

TEST_CASE("a turn regulates the force too: below F_min it squeezes by lambda", "[state_machine]") {
  Rig rig;
  rig.grasp(2.2);
  const double squeeze = rig.last.squeeze_mm;
  rig.touch(1.2);
  rig.step(Command::turn_ccw);
  CHECK(rig.step().squeeze_mm == Approx(squeeze + 1.0));
}

TEST_CASE("moves end when the fingers settle, or after a timeout", "[state_machine]") {
  Rig rig;
  drive_to(rig, State::move);
  // Still moving: no end.
  for (int i = 0; i < 50; ++i) {
    rig.in.joints[1].distal_rad += deg_to_rad(0.5);
    REQUIRE(rig.step().state == State::move);
  }
  // Now still: it settles after settle_time.
  Outputs out = rig.run_for(rig.config.params.settle_time_s + 0.02);
  CHECK(out.state == State::grasp);
  Rig slow;
  drive_to(slow, State::move);
  Event ended = Event::none;
  for (int i = 0; i < 400 && slow.core.state() == State::move; ++i) {
    slow.in.joints[1].distal_rad += deg_to_rad(0.3);
    ended = slow.step().event;
  }
  CHECK(ended == Event::move_timeout);
  CHECK(slow.core.state() == State::grasp);
}

TEST_CASE("a move settles only once the hand has its targets, timed from then", "[state_machine]") {
  Rig rig;
  drive_to(rig, State::move);
  // The link holds the targets back (the hand's last move still under way): the fingers stand
  // still, as they would on their way to the old targets' end, and the move is not over.
  rig.in.targets_pending = true;
  REQUIRE(rig.run_for(1.0).state == State::move);
  rig.in.targets_pending = false;
  double waited_s = 0.0;
  while (rig.step().state == State::move && waited_s < 1.0) waited_s += 0.01;
  CHECK(rig.last.event == Event::move_done);
  CHECK(waited_s == Approx(rig.config.params.settle_time_s).margin(0.015));
  // Targets that never reach the hand still end the move at its timeout.
  Rig stuck;
  drive_to(stuck, State::move);
  stuck.in.targets_pending = true;
  Event ended = Event::none;
  for (int i = 0; i < 400 && stuck.core.state() == State::move; ++i) ended = stuck.step().event;
  CHECK(ended == Event::move_timeout);
}

namespace {

/// Steps a rig in S_move whose hand reports its move to end `ends_after_s` from now, until the
/// move is over or `limit_s` has passed; returns how long it took.
double end_reported_move(Rig& rig, double ends_after_s, double limit_s = 1.0) {
  const double end_s = rig.in.time_s + ends_after_s;
  const double from_s = rig.in.time_s;
  while (rig.core.state() == State::move && rig.in.time_s - from_s < limit_s) {
    rig.in.move_ends_in_s = end_s - (rig.in.time_s + 0.01);
    rig.step();
  }
  return rig.in.time_s - from_s;
}

}  // namespace

TEST_CASE("a move the hand reports ended is over once two readings and then two frames agree", "[state_machine]") {
  // Readings and frames every step: the first reading after the move's end, the second agrees, a
  // frame since then, and the next agrees.
  Rig rig;
  drive_to(rig, State::move);
  CHECK(end_reported_move(rig, 0.025) == Approx(0.05).margin(0.005));
  CHECK(rig.last.event == Event::move_done);
  REQUIRE(rig.config.params.settle_time_s > 0.1);
  // The frames it ended on show the move's effect: the next step is planned on them at once.
  rig.step(Command::turn_ccw);
  CHECK(rig.step().event == Event::turn_started);

  // Frames 45 ms old: it waits for one taken since the fingers were seen still.
  Rig late;
  drive_to(late, State::move);
  late.in.tactile_age_s = 0.045;
  CHECK(end_reported_move(late, 0.025) == Approx(0.09).margin(0.005));

  // Fingers that still give after the move's end: it waits until two readings agree.
  Rig giving;
  drive_to(giving, State::move);
  const double end_s = giving.in.time_s + 0.02;
  for (int i = 0; i < 10; ++i) {
    giving.in.move_ends_in_s = end_s - (giving.in.time_s + 0.01);
    giving.in.joints[0].distal_rad += deg_to_rad(0.5);
    REQUIRE(giving.step().state == State::move);
  }
  // The last of them is the first still reading: the next one agrees with it.
  CHECK(end_reported_move(giving, end_s - giving.in.time_s) == Approx(0.02).margin(0.005));
  // An object that rolls on under still fingers: it waits until two frames agree.
  Rig rolling;
  drive_to(rolling, State::move);
  const double rolling_end_s = rolling.in.time_s + 0.005;
  for (int i = 0; i < 10; ++i) {
    rolling.in.move_ends_in_s = rolling_end_s - (rolling.in.time_s + 0.01);
    for (Contact& c : rolling.in.contacts) c.along_mm += 0.3;
    REQUIRE(rolling.step().state == State::move);
  }
  CHECK(end_reported_move(rolling, rolling_end_s - rolling.in.time_s) == Approx(0.01).margin(0.005));
}

TEST_CASE("a move the hand reports is not over before its end, nor while the hand lacks the targets",
          "[state_machine]") {
  // Fingers still and frames fresh all along: the move lasts as long as the hand said.
  Rig rig;
  drive_to(rig, State::move);
  CHECK(end_reported_move(rig, 0.095) == Approx(0.12).margin(0.005));
  // Targets not yet taken: the move's end reported is the last move's, and says nothing.
  Rig pending;
  drive_to(pending, State::move);
  pending.in.targets_pending = true;
  pending.in.move_ends_in_s = -1.0;
  REQUIRE(pending.run_for(0.5).state == State::move);
  // Readings older than the move's end do not count.
  Rig old;
  drive_to(old, State::move);
  old.in.joints_age_s = 0.03;
  CHECK(end_reported_move(old, 0.015) == Approx(0.07).margin(0.005));
}

TEST_CASE("a force adjustment's tactile frames count only from settle_time after the hand has it", "[state_machine]") {
  Rig rig;
  rig.grasp(2.2);
  rig.touch(1.2);  // below F_min: the next regulation squeezes
  for (int i = 0; i < 100 && rig.last.event != Event::force_adjusted; ++i) rig.step();
  REQUIRE(rig.last.event == Event::force_adjusted);
  const double squeeze = rig.last.squeeze_mm;
  // The adjustment waits on the link for a second; frames meanwhile show the force before it.
  rig.in.targets_pending = true;
  for (int i = 0; i < 100; ++i) REQUIRE(rig.step().squeeze_mm == squeeze);
  rig.step(Command::turn_ccw);
  REQUIRE(rig.step().state == State::turn_ccw);  // the turn waits for a frame that shows it
  rig.in.targets_pending = false;
  double waited_s = 0.0;
  while (rig.step().state == State::turn_ccw && waited_s < 1.0) waited_s += 0.01;
  CHECK(rig.last.event == Event::turn_started);
  CHECK(waited_s == Approx(rig.config.params.settle_time_s).margin(0.015));
}

TEST_CASE("holding idle regulates the force into the band", "[state_machine]") {
  Rig rig(without_carry_grip());
  rig.grasp(2.2);
  const double squeeze = rig.last.squeeze_mm;
  SECTION("in band: the targets do not change") {
    for (int i = 0; i < 200; ++i) REQUIRE_FALSE(rig.step().targets_changed);
  }
  SECTION("too weak: squeeze by lambda, once per regulation interval") {
    rig.touch(1.4);
    int adjustments = 0;
    for (int i = 0; i < 100; ++i) adjustments += rig.step().event == Event::force_adjusted;
    CHECK(adjustments == 4);  // 1 s at one per 0.25 s
    CHECK(rig.last.squeeze_mm == Approx(squeeze + 4.0));
    // The commanded contact distance is the measured one less the squeeze.
    const VirtualLink link = virtual_link(pad_point(rig.config.hand.tip_pad, 20.0).position_mm);
    const Vec2 p1 = forward_contact(rig.config.hand, 0, rig.last.targets[0], link);
    const Vec2 p2 = forward_contact(rig.config.hand, 1, rig.last.targets[1], link);
    CHECK((p2 - p1).norm() == Approx(rig.last.contact_distance_mm - rig.last.squeeze_mm));
    // The squeeze is bounded.
    rig.run_for(5.0);
    CHECK(rig.last.squeeze_mm == rig.config.params.max_squeeze_mm);
  }
  SECTION("too strong: release by a quarter lambda, never below zero squeeze") {
    rig.touch(1.4);
    rig.run_for(1.0);
    REQUIRE(rig.last.squeeze_mm == Approx(squeeze + 4.0));
    rig.touch(3.0);  // in band for a regulation interval
    rig.run_for(0.3);
    rig.touch(rig.config.params.force_band.max_n + 0.5);
    int adjustments = 0;
    for (int i = 0; i < 100; ++i) adjustments += rig.step().event == Event::force_adjusted;
    CHECK(adjustments == 4);
    CHECK(rig.last.squeeze_mm == Approx(squeeze + 4.0 - 4 * rig.config.params.force_band.release_step_mm));
    rig.run_for(10.0);
    CHECK(rig.last.squeeze_mm == 0.0);
    CHECK(rig.last.state == State::grasp);
  }
}

TEST_CASE("a force adjustment waits for a tactile frame that shows the last one's effect", "[state_machine]") {
  CoreConfig config;
  config.params.max_input_age_s = 3.0;  // readings this old still count (a slow link)
  Rig rig(config);
  rig.grasp(2.2);
  rig.touch(1.2);  // too weak
  int adjustments = 0;
  for (int i = 0; i < 100 && adjustments == 0; ++i) adjustments += rig.step().event == Event::force_adjusted;
  REQUIRE(adjustments == 1);
  // No newer frame comes: the one that asked for the adjustment is not acted on again.
  for (int i = 0; i < 200; ++i) {
    rig.in.tactile_age_s += 0.01;
    adjustments += rig.step().event == Event::force_adjusted;
  }
  CHECK(adjustments == 1);
  // A frame taken after the adjustment settled allows the next one.
  rig.in.tactile_age_s = 0.0;
  for (int i = 0; i < 20; ++i) adjustments += rig.step().event == Event::force_adjusted;
  CHECK(adjustments == 2);
}

TEST_CASE("a turn waits for a tactile frame taken since the last move ended", "[state_machine]") {
  CoreConfig config;
  config.params.max_input_age_s = 3.0;  // readings this old still count (a slow link)
  Rig rig(config);
  rig.grasp(2.2);
  rig.step(Command::turn_ccw);
  REQUIRE(rig.run_for(1.0).state == State::grasp);  // the move ended and settled
  // The frames stop coming: the newest, too weak, was taken before that move ended.
  rig.touch(1.2);
  rig.in.tactile_age_s = 1.0;
  const double squeeze = rig.last.squeeze_mm;
  rig.step(Command::turn_ccw);
  for (int i = 0; i < 100; ++i) {
    rig.in.tactile_age_s += 0.01;
    const Outputs out = rig.step();
    REQUIRE_FALSE(out.targets_changed);
    REQUIRE(out.state == State::turn_ccw);
  }
  CHECK(rig.last.squeeze_mm == squeeze);
  // Older than max_input_age_s: refused as stale, the grasp as it was.
  rig.in.tactile_age_s = 3.5;
  CHECK(rig.step().refusal == Refusal::stale_input);
  CHECK(rig.last.squeeze_mm == squeeze);
  // A frame taken since: turned, its force acted on once.
  rig.in.tactile_age_s = 0.0;
  rig.step(Command::turn_ccw);
  const Outputs turned = rig.step();
  CHECK(turned.event == Event::turn_started);
  CHECK(turned.squeeze_mm == Approx(squeeze + 1.0));
}

TEST_CASE("an object lost while holding is reported, and turning stops", "[state_machine]") {
  for (const State from : {State::grasp, State::move}) {
    Rig rig;
    drive_to(rig, from);
    rig.release();
    // A blip shorter than lost_after_s is not a loss.
    rig.run_for(0.2);
    rig.touch(2.2);
    rig.step();
    REQUIRE(rig.core.state() != State::init);
    rig.release();
    Event event = Event::none;
    for (int i = 0; i < 40 && event != Event::object_lost; ++i) event = rig.step().event;
    INFO(to_string(from));
    CHECK(event == Event::object_lost);
    CHECK(rig.last.state == State::init);
    CHECK_FALSE(rig.last.grasp_established);
    // The fingers hold still where they are rather than opening or closing.
    CHECK(rig.last.targets[0].proximal_rad == rig.in.joints[0].proximal_rad);
    CHECK(rig.step(Command::turn_cw).refusal == Refusal::not_grasped);
  }
}

TEST_CASE("force falling below lost_force_n is a loss too", "[state_machine]") {
  Rig rig;
  rig.grasp();
  rig.touch(0.2);
  rig.run_for(0.35);
  CHECK(rig.core.state() == State::init);
}

TEST_CASE("stale readings: nothing is decided from them", "[state_machine]") {
  Rig rig;
  rig.grasp();
  rig.in.tactile_age_s = 0.5;
  rig.release();
  rig.run_for(2.0);  // would be a loss if the readings were fresh
  CHECK(rig.core.state() == State::grasp);
  rig.step(Command::turn_cw);
  const Outputs out = rig.step();
  CHECK(out.state == State::grasp);
  CHECK(out.event == Event::turn_refused);
  CHECK(out.refusal == Refusal::stale_input);
  CHECK_FALSE(out.inputs_fresh);
  rig.in.tactile_age_s = 0.0;
  rig.in.joints_age_s = 0.3;
  rig.touch(2.2);
  rig.step(Command::turn_ccw);
  CHECK(rig.step().refusal == Refusal::stale_input);
}

TEST_CASE("a turn with a pad out of contact is refused", "[state_machine]") {
  Rig rig;
  rig.grasp();
  rig.step(Command::turn_cw);
  rig.in.contacts[1] = Contact{};
  const Outputs out = rig.step();
  CHECK(out.refusal == Refusal::no_contact);
  CHECK(out.state == State::grasp);
  CHECK_FALSE(out.planned_friction);  // refused before any turn was computed: nothing to judge
}

TEST_CASE("non-finite readings are treated as unusable, never propagated", "[state_machine]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Rig rig;
  rig.grasp();
  const OpposedJoints held = rig.last.targets;
  SECTION("joints") { rig.in.joints[0].distal_rad = nan; }
  SECTION("force") { rig.in.contacts[0].force_n = nan; }
  SECTION("position") { rig.in.contacts[1].along_mm = std::numeric_limits<double>::infinity(); }
  SECTION("ages") { rig.in.tactile_age_s = nan; }
  for (int i = 0; i < 100; ++i) {
    const Outputs out = rig.step(i % 2 ? Command::turn_cw : Command::none);
    REQUIRE(std::isfinite(out.targets[0].proximal_rad));
    REQUIRE(std::isfinite(out.targets[1].distal_rad));
    REQUIRE(std::isfinite(out.orientation_rad));
  }
  rig.step();
  CHECK(rig.core.state() == State::grasp);
  CHECK(rig.last.targets[0].proximal_rad == held[0].proximal_rad);
}

TEST_CASE("turn refusals carry their reason", "[state_machine]") {
  SECTION("fingers stretched out: the next points are out of reach") {
    Rig rig;
    const VirtualLink link = virtual_link(pad_point(rig.config.hand.tip_pad, 20.0).position_mm);
    // e = θd + ψ = 0: the contact is as far from the base as it can be.
    rig.in.joints = symmetric(0.0, -rad_to_deg(std::numbers::pi / 2 - link.angle_rad));
    rig.grasp(2.2);
    for (const Command dir : {Command::turn_cw, Command::turn_ccw}) {
      rig.step(dir);
      const Outputs out = rig.step();
      CHECK(out.refusal == Refusal::unreachable);
      CHECK(out.event == Event::turn_refused);
      CHECK_FALSE(out.planned_friction);
      CHECK(out.state == State::grasp);
      CHECK_FALSE(out.targets_changed);
    }
  }
  SECTION("a joint at its limit") {
    CoreConfig config{};
    config.hand.joint_max_rad = deg_to_rad(30.05);
    Rig rig(config);
    // Turning either way flexes one of the distal joints further; they are at 30°.
    rig.in.joints = symmetric(-10.0, 30.0);
    rig.grasp(2.2);
    for (const Command dir : {Command::turn_cw, Command::turn_ccw}) {
      rig.step(dir);
      const Outputs out = rig.step();
      CHECK(out.refusal == Refusal::joint_limit);
      CHECK(out.state == State::grasp);
      CHECK(out.orientation_uncertainty_rad == 0.0);  // only the friction check's refusals add to it
    }
  }
  SECTION("pads tilted to the edge of the friction cone: both turns refused for friction") {
    Rig rig;
    // Contacts on the flat part, fingertips tilted 21.75° inwards: the pad normals are 21.75°
    // below the horizontal segment, α = 21.80°, and a turn either way tips one past it.
    rig.in.joints = symmetric(-10.0, 31.75);
    rig.grasp(2.2, 10.0);
    REQUIRE(rig.last.current_friction.holds);
    CHECK(rad_to_deg(rig.last.current_friction.normal_angle_rad[0]) == Approx(21.75));
    const ManipulationParams& p = rig.config.params;
    double uncertainty_rad = rig.last.orientation_uncertainty_rad;
    for (const Command dir : {Command::turn_cw, Command::turn_ccw}) {
      rig.step(dir);
      const Outputs out = rig.step();
      CHECK(out.refusal == Refusal::friction);
      REQUIRE(out.planned_friction);
      CHECK_FALSE(out.planned_friction->holds);
      CHECK(out.state == State::grasp);
      // Held at the cone's edge the object creeps unseen: each refusal adds to the uncertainty.
      CHECK(out.orientation_uncertainty_rad ==
            Approx(uncertainty_rad + p.uncertainty_per_friction_refusal * p.turn_step_rad));
      uncertainty_rad = out.orientation_uncertainty_rad;
    }
  }
}

TEST_CASE("opening ends the grasp and drives to the open pose", "[state_machine]") {
  Rig rig;
  rig.grasp();
  const Outputs out = rig.step(Command::open);
  CHECK(out.state == State::open);
  CHECK(out.targets_changed);
  CHECK_FALSE(out.grasp_established);
  CHECK(out.targets[1].distal_rad == rig.config.params.open_pose.distal_rad);
  rig.run_for(rig.config.params.move_timeout_s + 0.05);  // the fingers never get there
  CHECK(rig.core.state() == State::init);
}

TEST_CASE("the same inputs give the same outputs", "[state_machine]") {
  Rig a, b;
  const Command script[] = {Command::close, Command::none,     Command::none, Command::turn_cw,
                            Command::none,  Command::turn_ccw, Command::open};
  for (int i = 0; i < 300; ++i) {
    const Command c = script[i % std::size(script)];
    if (i == 5) a.touch(2.3), b.touch(2.3);
    a.in.joints[0].proximal_rad += 1e-4, b.in.joints[0].proximal_rad += 1e-4;
    const Outputs oa = a.step(c), ob = b.step(c);
    REQUIRE(std::memcmp(&oa.targets, &ob.targets, sizeof oa.targets) == 0);
    REQUIRE(oa.state == ob.state);
    REQUIRE(oa.event == ob.event);
    REQUIRE(oa.orientation_rad == ob.orientation_rad);
  }
}
