// SPDX-License-Identifier: Apache-2.0
// What the core does about the pads' extent and about slips: turns refused near a pad's end,
// slips reported with their evidence, the grip raised and squeezed, turns held back until the
// grip is still, and the estimate's uncertainty.
#include "rig.hpp"

#include <catch2/catch.hpp>

#include <algorithm>

using namespace sdh;
using namespace sdh::test;

namespace {

/// One turn press in `command`'s sense, the contacts moved by `rolled_mm` while the fingers move,
/// then held until the step has settled. Returns the press's decisive output.
Outputs press(Rig& rig, Command command, double rolled_mm = 0.0) {
  Outputs decided = rig.step(command);
  // A turn waits for a tactile frame that shows the grasp as it is; the rig's are always new.
  for (int i = 0; i < 100 && decided.event != Event::turn_started && decided.event != Event::turn_refused; ++i) {
    decided = rig.step();
  }
  if (decided.event != Event::turn_started) return decided;
  for (Contact& c : rig.in.contacts) c.along_mm += rolled_mm;
  rig.run_for(0.5);
  return decided;
}

/// Both contacts moved along their pads by `mm_per_step` each control step for `steps` steps;
/// returns the first slip seen.
SlipReport creep(Rig& rig, double mm_per_step, int steps) {
  for (int i = 0; i < steps; ++i) {
    for (Contact& c : rig.in.contacts) c.along_mm += mm_per_step;
    const Outputs out = rig.step();
    if (out.slip.detected()) return out.slip;
  }
  return {};
}

}  // namespace

TEST_CASE("a contact at its pad's very end is no contact to turn on", "[slip]") {
  for (const double along_mm : {1.7, 40.0}) {
    Rig rig;
    rig.grasp(2.2, along_mm);
    const Outputs out = press(rig, Command::turn_ccw);
    CHECK(out.refusal == Refusal::pad_edge);
    CHECK(out.event == Event::turn_refused);
    CHECK_FALSE(out.targets_changed);
  }
  Rig rig;
  rig.grasp(2.2, 20.0);
  rig.in.contacts[1].across_mm = 7.5;  // the pad's side edge is 10.2 mm from its centre line
  CHECK(press(rig, Command::turn_ccw).refusal == Refusal::pad_edge);
}

TEST_CASE("a turn that would roll a contact to within the margin of its pad's end is refused", "[slip]") {
  Rig rig(without_carry_grip());
  rig.grasp(2.2, 30.0);
  const double limit_mm = rig.config.hand.tip_pad.surface_length_mm() - rig.config.params.pad_tip_margin_mm;
  // Each step rolls the contacts 2 mm towards the tips: the core learns it, and refuses the step
  // that would take them past the margin, before they get there.
  int executed = 0;
  for (int n = 0; n < 10; ++n) {
    const Outputs out = press(rig, Command::turn_ccw, 2.0);
    if (out.event != Event::turn_started) {
      CHECK(out.refusal == Refusal::pad_edge);
      break;
    }
    ++executed;
  }
  CHECK(executed >= 3);
  CHECK(rig.in.contacts[0].along_mm <= limit_mm);
  CHECK(rig.in.contacts[0].along_mm + 2.0 > limit_mm);
  // The other way rolls them back from the end: allowed, even from within the margin (a contact
  // that crept there while the operator pushed on at the limit must not lock the object in).
  for (Contact& c : rig.in.contacts) c.along_mm = limit_mm + 0.5;
  rig.run_for(2 * rig.config.params.slip_quiet_s);  // that creep is a slip: turns wait it out
  CHECK(press(rig, Command::turn_ccw, 2.0).refusal == Refusal::pad_edge);
  CHECK(press(rig, Command::turn_cw, -2.0).event == Event::turn_started);
}

TEST_CASE("with the pad-edge bound off, a contact at the pad's end is turned on", "[slip]") {
  CoreConfig config;
  config.params.enforce_pad_edge = false;
  Rig rig(config);
  rig.grasp(2.2, 1.7);
  CHECK(press(rig, Command::turn_ccw).event == Event::turn_started);
}

TEST_CASE("a slide at rest is a slip: reported with its evidence, the grip squeezes, turns wait", "[slip]") {
  Rig rig(without_carry_grip());
  rig.grasp(2.2);
  rig.run_for(1.0);
  const double squeeze = rig.last.squeeze_mm;
  // 5 mm/s towards the joints on both pads.
  const SlipReport slip = creep(rig, -0.05, 100);
  REQUIRE(slip.detected());
  CHECK(rig.last.event == Event::slip);
  CHECK(slip.kind == SlipKind::slide);
  CHECK(slip.along_mm[0] < 0.0);
  CHECK(slip.along_mm[1] < 0.0);
  CHECK(slip.speed_mm_s == Approx(5.0).margin(2.5));
  CHECK(rig.last.grip_raise_n == rig.config.params.grip_step_n);
  // The grip squeezes by λ on the next frame, without waiting for the regulation interval.
  rig.step();
  CHECK(rig.last.squeeze_mm == Approx(squeeze + rig.config.params.force_band.step_mm));
  // Turns wait while slips keep coming, and for slip_quiet_s after the last.
  CHECK(press(rig, Command::turn_ccw).refusal == Refusal::slip);
  CHECK(press(rig, Command::turn_cw).refusal == Refusal::slip);
  rig.run_for(rig.config.params.slip_quiet_s);
  CHECK(press(rig, Command::turn_ccw).event == Event::turn_started);
}

TEST_CASE("each slip raises the force band: F_max up to max_grip_force_n, F_min to half the band's width below it",
          "[slip]") {
  Rig rig(without_carry_grip());
  rig.grasp(2.2);
  const ManipulationParams& p = rig.config.params;
  for (int n = 0; n < 2; ++n) {
    rig.run_for(0.5);
    REQUIRE(creep(rig, -0.05, 100).detected());
  }
  CHECK(rig.last.grip_raise_n == Approx(2 * p.grip_step_n));
  // The raised band is the regulator's: 2.2 N, in the configured band, is now too weak.
  rig.run_for(1.0);
  const double squeeze = rig.last.squeeze_mm;
  rig.run_for(1.0);
  CHECK(rig.last.squeeze_mm > squeeze);
  for (int n = 0; n < 20; ++n) {
    rig.run_for(0.5);
    creep(rig, -0.05, 100);
  }
  const double half_width = 0.5 * (p.force_band.max_n - p.force_band.min_n);
  CHECK(rig.last.grip_raise_n == Approx(p.max_grip_force_n - half_width - p.force_band.min_n));
  // The band is now [max_grip_force_n - half its width, max_grip_force_n].
  rig.touch(p.max_grip_force_n - 0.1);
  rig.run_for(1.0);
  const double raised = rig.last.squeeze_mm;
  rig.run_for(1.0);
  CHECK(rig.last.squeeze_mm == raised);
  rig.touch(p.max_grip_force_n + 0.1);
  rig.run_for(0.3);
  CHECK(rig.last.squeeze_mm < raised);
  rig.touch(p.max_grip_force_n - half_width - 0.1);
  rig.run_for(0.3);
  CHECK(rig.last.squeeze_mm > raised - p.force_band.step_mm);
}

TEST_CASE("a grasp force that falls away at rest is a slip", "[slip]") {
  Rig rig;
  rig.grasp(2.4);
  rig.run_for(1.0);
  for (int i = 0; i < 100 && !rig.last.slip.detected(); ++i) {
    for (Contact& c : rig.in.contacts) c.force_n = std::max(1.55, c.force_n - 0.02);
    rig.step();
  }
  CHECK(rig.last.slip.kind == SlipKind::force_drop);
  CHECK(rig.last.slip.force_drop_n > 0.3 * 2.4);
}

TEST_CASE("a step that rolls unlike the last is a slip, and turns wait in that sense only", "[slip]") {
  Rig rig(without_carry_grip());
  rig.grasp(2.2);
  REQUIRE(press(rig, Command::turn_ccw, 0.5).event == Event::turn_started);
  REQUIRE(press(rig, Command::turn_ccw, 0.5).event == Event::turn_started);
  CHECK_FALSE(rig.last.slip.detected());
  // This step the contacts ran 3 mm towards the joints instead of rolling 0.5 mm to the tips.
  rig.step(Command::turn_ccw);
  REQUIRE(rig.step().event == Event::turn_started);
  for (Contact& c : rig.in.contacts) c.along_mm -= 3.0;
  bool slipped = false;
  for (int i = 0; i < 50 && !slipped; ++i) slipped = rig.step().slip.kind == SlipKind::rolling;
  REQUIRE(slipped);
  CHECK(rig.last.slip.distance_mm == Approx(3.5).margin(1e-9));
  rig.run_for(0.2);
  CHECK(press(rig, Command::turn_ccw).refusal == Refusal::slip);
  CHECK(press(rig, Command::turn_cw).event == Event::turn_started);
}

TEST_CASE("with slip handling off a slip is still reported, and nothing reacts to it", "[slip]") {
  CoreConfig config;
  config.params.enforce_slip_handling = false;
  Rig rig(config);
  rig.grasp(2.2);
  rig.run_for(1.0);
  const double squeeze = rig.last.squeeze_mm;
  REQUIRE(creep(rig, -0.05, 100).detected());
  CHECK(rig.last.event == Event::slip);
  rig.step();
  CHECK(rig.last.grip_raise_n == 0.0);
  CHECK(rig.last.squeeze_mm == squeeze);
  CHECK(press(rig, Command::turn_ccw).event == Event::turn_started);
}

TEST_CASE("the estimate's uncertainty grows with each step and each slip, and says when it is not trusted", "[slip]") {
  Rig rig;
  rig.grasp(2.2);
  const ManipulationParams& p = rig.config.params;
  CHECK(rig.last.orientation_uncertainty_rad == 0.0);
  CHECK(rig.last.orientation_trusted);
  const Outputs turned = press(rig, Command::turn_ccw);
  REQUIRE(turned.event == Event::turn_started);
  // A step planned nearer the cone's edge adds more.
  const FrictionCheck& cone = *turned.planned_friction;
  const double cone_use = std::max(cone.normal_angle_rad[0], cone.normal_angle_rad[1]) / cone.cone_half_angle_rad;
  const double per_step = (p.uncertainty_per_turn + p.uncertainty_per_turn_at_cone_edge * cone_use) * p.turn_step_rad;
  CHECK(rig.last.orientation_uncertainty_rad == Approx(per_step));
  rig.run_for(1.0);
  const SlipReport slip = creep(rig, -0.05, 100);
  REQUIRE(slip.detected());
  CHECK(rig.last.orientation_uncertainty_rad == Approx(per_step + p.uncertainty_per_slip_mm_rad * slip.distance_mm));
  // Slip after slip, the estimate stops being trustworthy; a new grasp starts afresh.
  for (int n = 0; n < 10; ++n) {
    rig.run_for(0.5);
    creep(rig, -0.1, 100);
  }
  CHECK_FALSE(rig.last.orientation_trusted);
  rig.step(Command::open);
  rig.release();
  rig.run_for(1.0);
  rig.grasp(2.2);
  CHECK(rig.last.orientation_uncertainty_rad == 0.0);
  CHECK(rig.last.orientation_trusted);
}

TEST_CASE("the carry grip: squeezed to carry_force_n, released only above max_grip_force_n, for the whole grasp",
          "[slip]") {
  Rig rig;
  const ManipulationParams& p = rig.config.params;
  REQUIRE(p.carry_force_n > p.force_band.max_n);
  rig.grasp(p.carry_force_n - 1.0);  // in the configured band, too weak to carry an unknown weight
  int squeezes = 0;
  for (int i = 0; i < 60; ++i) squeezes += rig.step().event == Event::force_adjusted;
  CHECK(squeezes == 2);              // one per regulation interval
  rig.touch(p.carry_force_n + 0.2);  // and now above the configured band's F_max
  const double squeeze = rig.last.squeeze_mm;
  REQUIRE(squeeze > 0.0);
  for (int i = 0; i < 1000; ++i) REQUIRE(rig.step().squeeze_mm == squeeze);  // 10 s: kept
  rig.touch(p.max_grip_force_n + 0.5);  // an overshoot beyond the most the pads may press
  rig.run_for(0.2);                     // within a regulation interval: one release
  CHECK(rig.last.squeeze_mm == Approx(squeeze - p.force_band.release_step_mm));
  rig.touch(p.max_grip_force_n - 0.2);
  const double kept = rig.last.squeeze_mm;
  for (int i = 0; i < 1000; ++i) REQUIRE(rig.step().squeeze_mm == kept);
}

TEST_CASE("without a carry grip the band is the configured one from the grasp on", "[slip]") {
  Rig rig(without_carry_grip());
  rig.grasp(2.2);
  rig.touch(1.2);
  rig.run_for(0.6);  // too weak: squeezed
  const double squeeze = rig.last.squeeze_mm;
  REQUIRE(squeeze > 0.0);
  rig.touch(rig.config.params.force_band.max_n + 0.5);  // and overshoots F_max: released
  rig.run_for(0.3);
  CHECK(rig.last.squeeze_mm == Approx(squeeze - rig.config.params.force_band.release_step_mm));
}

TEST_CASE("a grip above the band is loosened before a turn, with the fingers still, and the step never loosens",
          "[slip]") {
  Rig rig(without_carry_grip());
  const ManipulationParams& p = rig.config.params;
  rig.grasp(2.2);
  rig.touch(1.2);
  rig.run_for(0.6);  // squeezed twice
  rig.touch(2.2);
  const double squeeze = rig.last.squeeze_mm;
  REQUIRE(squeeze > 0.0);
  rig.touch(p.force_band.max_n + 0.5);  // above the band when the operator presses
  rig.step(Command::turn_ccw);
  Outputs out = rig.step();
  for (int i = 0; i < 20 && out.event != Event::force_adjusted; ++i) out = rig.step();
  REQUIRE(out.event == Event::force_adjusted);
  CHECK(out.state == State::turn_ccw);  // the turn waits
  CHECK(out.squeeze_mm == Approx(squeeze - p.force_band.release_step_mm));
  rig.touch(p.force_band.max_n - 0.5);  // the loosened grip is in the band
  // The slip watch takes its reference at the loosened grip and judges a few frames first.
  int waited = 0;
  for (; waited < 100 && out.event != Event::turn_started; ++waited) out = rig.step();
  REQUIRE(out.event == Event::turn_started);
  CHECK(waited * 0.01 >= p.settle_time_s + 0.05);
  // The step keeps the loosened squeeze: a turn only ever squeezes.
  CHECK(out.squeeze_mm == Approx(squeeze - p.force_band.release_step_mm));
}

TEST_CASE("a slide while a grip is loosened for a turn is seen, and the turn is refused", "[slip]") {
  Rig rig(without_carry_grip());
  const ManipulationParams& p = rig.config.params;
  rig.grasp(2.2);
  rig.touch(1.2);
  rig.run_for(0.6);
  rig.touch(p.force_band.max_n + 0.5);
  rig.step(Command::turn_ccw);
  Outputs out{};
  SlipReport slip{};
  for (int i = 0; i < 200 && out.event != Event::turn_started && out.event != Event::turn_refused; ++i) {
    if (out.event == Event::force_adjusted) rig.touch(p.force_band.max_n - 0.5);  // loosened into the band
    for (Contact& c : rig.in.contacts) c.along_mm -= 0.2;                         // and the object slides at 20 mm/s
    out = rig.step();
    if (out.slip.detected()) slip = out.slip;
  }
  CHECK(slip.kind == SlipKind::slide);
  CHECK(out.event == Event::turn_refused);
  CHECK(out.refusal == Refusal::slip);
}

TEST_CASE("a grasp whose contacts lie outside the friction cone is never squeezed harder", "[slip]") {
  Rig rig(without_carry_grip());
  rig.grasp(2.2, 20.0);
  // One contact on the flat part, the other far out on the tip's arc: the normals no longer face
  // each other along the segment, and a squeeze would push the object out between the pads.
  rig.in.contacts[0].along_mm = 8.0;
  rig.in.contacts[1].along_mm = 40.0;
  rig.step();
  REQUIRE_FALSE(rig.last.current_friction.holds);
  rig.touch(1.2, 20.0);
  rig.in.contacts[0].along_mm = 8.0;
  rig.in.contacts[1].along_mm = 40.0;
  const double squeeze = rig.last.squeeze_mm;
  for (int i = 0; i < 100; ++i) REQUIRE(rig.step().event != Event::force_adjusted);
  // Nor does a slip squeeze it.
  REQUIRE(creep(rig, -0.05, 100).detected());
  rig.run_for(0.3);
  CHECK(rig.last.squeeze_mm == squeeze);
  // Back inside the cone, the weak grip squeezes.
  rig.touch(1.2, 20.0);
  rig.run_for(0.6);
  CHECK(rig.last.squeeze_mm > squeeze);
}

TEST_CASE("a slide while the regulator releases is seen: force adjustments do not blind the watch", "[slip]") {
  Rig rig(without_carry_grip());
  rig.grasp(2.2);
  rig.touch(1.2);
  rig.run_for(0.6);
  rig.touch(rig.config.params.force_band.max_n + 0.5);
  // The regulator releases every regulation interval, and the object slides at 2 mm/s meanwhile.
  int adjustments = 0;
  SlipReport slip{};
  for (int i = 0; i < 200 && !slip.detected(); ++i) {
    for (Contact& c : rig.in.contacts) c.along_mm -= 0.02;
    const Outputs out = rig.step();
    adjustments += out.event == Event::force_adjusted;
    slip = out.slip;
  }
  CHECK(adjustments >= 1);
  CHECK(slip.kind == SlipKind::slide);
}
