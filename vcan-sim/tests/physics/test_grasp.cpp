// SPDX-License-Identifier: Apache-2.0
// The emulator's validity as a grasp: holding, dropping, slipping outside the friction cone,
// and a bounded force when the fingers are commanded into the object.

#include "sim_rig.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using Catch::Detail::Approx;
using namespace sdh;
using namespace sdh::sim;
using namespace sdh::sim::test;

namespace {

constexpr double kSqueezeFor2N_mm = 0.8;  // measured: 2.2–2.9 N/mm at the fingertip pads

double displacement_mm(const GroundTruth& a, const GroundTruth& b) {
  return std::hypot(a.object_x_mm - b.object_x_mm, a.object_z_mm - b.object_z_mm);
}

}  // namespace

TEST_CASE("Every shipped object is held for 10 s by a 2 N pinch with creep below 0.5 mm") {
  for (const std::string& name : shipped_scenarios()) {
    CAPTURE(name);
    const Scenario s = for_flat_pinch(name);
    Simulator sim(s);
    sim.set_targets(flat_pinch(HandGeometry{}, s.object, kSqueezeFor2N_mm));
    sim.start_move();
    run(sim, 1.5);
    const GroundTruth start = sim.truth();
    REQUIRE(start.released);
    CHECK(grasp_force_n(start) > 1.5);
    CHECK(grasp_force_n(start) < 3.0);
    run(sim, 10.0);
    CHECK_FALSE(sim.truth().dropped);
    CHECK(displacement_mm(sim.truth(), start) < 0.5);
    CHECK(std::abs(sim.truth().object_angle_rad - start.object_angle_rad) < deg_to_rad(0.5));
  }
}

TEST_CASE("Opening the fingers drops the object") {
  for (const std::string& name : {std::string("wood_block"), std::string("plastic_cylinder")}) {
    CAPTURE(name);
    const Scenario s = for_flat_pinch(name);
    Simulator sim(s);
    sim.set_targets(flat_pinch(HandGeometry{}, s.object, kSqueezeFor2N_mm));
    sim.start_move();
    run(sim, 1.5);
    REQUIRE_FALSE(sim.truth().dropped);
    sim.set_targets(
        {deg_to_rad(90.0), deg_to_rad(-15.0), deg_to_rad(25.0), 0.0, 0.0, deg_to_rad(-15.0), deg_to_rad(25.0)});
    sim.start_move();
    run(sim, 1.0);
    CHECK(sim.truth().dropped);
    CHECK(sim.truth().object_z_mm < 90.0);
  }
}

namespace {

/// Holds a light cylinder between tilted pads and returns how far it moved in 2 s.
double tilted_pinch_motion_mm(double tilt_rad, bool& dropped) {
  Scenario s = shipped("plastic_cylinder");
  // Light, so that gravity barely changes the cone the squeeze alone must stay within.
  s.object.mass_kg = 0.003;
  const TiltedPinch pinch = tilted_pinch(HandGeometry{}, s.object.radius_mm, tilt_rad, 1.0);
  s.object.z_mm = pinch.object_z_mm;
  Simulator sim(s);
  sim.set_targets(pinch.targets_rad);
  sim.start_move();
  for (int i = 0; i < 300 && !sim.truth().released; ++i) sim.step(0.01);
  REQUIRE(sim.truth().released);
  run(sim, 0.05);
  const GroundTruth start = sim.truth();
  run(sim, 2.0);
  dropped = sim.truth().dropped;
  return displacement_mm(sim.truth(), start);
}

}  // namespace

TEST_CASE("A grasp whose contact segment leaves the friction cone slips, inside it holds") {
  const double alpha = std::atan(shipped("plastic_cylinder").object.mu_true);
  bool dropped = false;
  SECTION("inside by 5 degrees") {
    CHECK(tilted_pinch_motion_mm(alpha - deg_to_rad(5.0), dropped) < 0.5);
    CHECK_FALSE(dropped);
  }
  SECTION("outside by 5 degrees") {
    CHECK(tilted_pinch_motion_mm(alpha + deg_to_rad(5.0), dropped) > 5.0);
    CHECK(dropped);
  }
}

TEST_CASE("A target inside the object gives a bounded force") {
  const Scenario s = for_flat_pinch("wood_block");
  SECTION("1 mm inside: on the order of 1-3 N") {
    Simulator sim(s);
    sim.set_targets(flat_pinch(HandGeometry{}, s.object, 1.0));
    sim.start_move();
    run(sim, 1.5);
    CHECK(grasp_force_n(sim.truth()) > 1.0);
    CHECK(grasp_force_n(sim.truth()) < 3.5);
  }
  SECTION("15 mm inside: saturated by the current limit, no explosion") {
    Simulator sim(s);
    sim.set_targets(flat_pinch(HandGeometry{}, s.object, 15.0));
    sim.start_move();
    run(sim, 2.0);
    const double force = grasp_force_n(sim.truth());
    CHECK(std::isfinite(force));
    CHECK(force > 5.0);
    CHECK(force < 30.0);
    CHECK(displacement_mm(sim.truth(), GroundTruth{.object_x_mm = 33.0, .object_z_mm = 112.0}) < 10.0);
    // A lower current limit lowers the force: the torque, not the position error, is bounded.
    sim.set_current_limits({0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2});
    run(sim, 1.0);
    CHECK(grasp_force_n(sim.truth()) < 0.6 * force);
  }
}

TEST_CASE("The hand-over lets go of a grip it feels, not of fingers that touch and leave") {
  const Scenario s = for_flat_pinch("wood_block");
  const SimConfig config;
  const auto both_press = [&](const GroundTruth& t) {
    return t.pads[0].normal_force_n + t.pads[1].normal_force_n >= config.release_force_n &&
           t.pads[2].normal_force_n + t.pads[3].normal_force_n >= config.release_force_n;
  };
  Simulator sim(s, config);
  sim.set_targets(flat_pinch(HandGeometry{}, s.object, kSqueezeFor2N_mm));
  sim.start_move();
  for (int i = 0; i < 3000 && !both_press(sim.truth()); ++i) sim.step(0.001);
  REQUIRE(both_press(sim.truth()));
  CHECK_FALSE(sim.truth().released);

  SECTION("held on: released once the averaged grip has lasted") {
    double pressed_s = 0.0;
    while (!sim.truth().released && pressed_s < 1.0) {
      sim.step(0.001);
      pressed_s += 0.001;
    }
    CHECK(pressed_s >= config.release_average_s);
    CHECK(pressed_s < 0.3);
  }
  SECTION("let go at once: the object stays where it was handed over") {
    sim.set_targets(
        {deg_to_rad(90.0), deg_to_rad(-15.0), deg_to_rad(25.0), 0.0, 0.0, deg_to_rad(-15.0), deg_to_rad(25.0)});
    sim.start_move();
    run(sim, 1.0);
    CHECK_FALSE(sim.truth().released);
    CHECK_FALSE(sim.truth().dropped);
    CHECK(sim.truth().object_z_mm == Approx(s.object.z_mm).margin(0.01));
  }
}

namespace {

/// The wood block made heavy: 250 g at μ 0.6 wants 2.04 N per finger to be carried.
Scenario heavy_block() {
  Scenario s = for_flat_pinch("wood_block");
  s.object.mass_kg = 0.25;
  return s;
}

double carrying_force_n(const ObjectSpec& o) { return o.mass_kg * 9.81 / (2.0 * o.mu_true); }

/// Steps in 1 ms until released or `limit_s`; returns the time taken.
double until_released(Simulator& sim, double limit_s) {
  double t = 0.0;
  while (!sim.truth().released && t < limit_s) {
    sim.step(0.001);
    t += 0.001;
  }
  return t;
}

}  // namespace

TEST_CASE("The hand-over holds a heavy object gripped too weakly until the grip carries it") {
  const Scenario s = heavy_block();
  SimConfig config;
  REQUIRE(config.trial_release);
  config.release_patience_s = 1e9;  // only the trials decide here
  Simulator sim(s, config);
  // About 1 N per finger: a firm touch, half of what the weight wants.
  sim.set_targets(flat_pinch(HandGeometry{}, s.object, 0.4));
  sim.start_move();
  run(sim, 3.0);
  REQUIRE(grasp_force_n(sim.truth()) > config.release_force_n);
  REQUIRE(grasp_force_n(sim.truth()) < carrying_force_n(s.object));
  CHECK_FALSE(sim.truth().released);
  CHECK(sim.release_trials() > 40);  // one each 0.05 s: they saw it slide every time
  CHECK(sim.truth().object_z_mm == Approx(s.object.z_mm).margin(0.01));
  // Squeezed harder, past the weight's share: let go, and the grip holds it.
  sim.set_targets(flat_pinch(HandGeometry{}, s.object, 1.6));
  sim.start_move();
  CHECK(until_released(sim, 1.0) < 0.5);
  REQUIRE(sim.truth().released);
  CHECK(grasp_force_n(sim.truth()) >= carrying_force_n(s.object));
  run(sim, 2.0);
  CHECK_FALSE(sim.truth().dropped);
  CHECK(sim.truth().object_z_mm > s.object.z_mm - 1.0);
}

TEST_CASE("The hand-over lets go of an object gripped firmly at its first trial") {
  for (const Scenario& s : {for_flat_pinch("wood_block"), heavy_block()}) {
    CAPTURE(s.object.mass_kg);
    const SimConfig config;
    Simulator sim(s, config);
    sim.set_targets(flat_pinch(HandGeometry{}, s.object, 1.6));
    sim.start_move();
    CHECK(until_released(sim, 2.0) < 2.0);
    REQUIRE(sim.truth().released);
    CHECK(sim.release_trials() == 1);
    run(sim, 1.0);
    CHECK_FALSE(sim.truth().dropped);
    CHECK(sim.truth().object_z_mm > s.object.z_mm - 1.0);
  }
}

TEST_CASE("Nobody lets go while the fingers still move") {
  // A slow squeeze: the fingers grip the block firmly long before their references stop.
  const Scenario s = for_flat_pinch("wood_block");
  SimConfig config;
  config.release_patience_s = 1e9;  // only the trials decide here
  Simulator sim(s, config);
  sim.set_targets(flat_pinch(HandGeometry{}, s.object, 2.5));
  std::array<double, kAxes> slow{};
  slow.fill(deg_to_rad(15.0));
  sim.set_velocities(slow);
  const double duration_s = sim.start_move();
  REQUIRE(duration_s > 1.0);
  double firm_at_s = -1.0;
  double t = 0.0;
  while (!sim.truth().released && t < duration_s + 1.0) {
    sim.step(0.001);
    t += 0.001;
    if (firm_at_s < 0.0 && grasp_force_n(sim.truth()) >= carrying_force_n(s.object)) firm_at_s = t;
  }
  REQUIRE(firm_at_s >= 0.0);
  CHECK(firm_at_s < duration_s - 0.2);  // carried well before the end of the move...
  REQUIRE(sim.truth().released);
  CHECK(t >= duration_s - 1e-3);  // ...and let go of only once it ended
  run(sim, 1.0);
  CHECK_FALSE(sim.truth().dropped);
}

TEST_CASE("The hand-over's trials leave the real state alone") {
  // The same weak grip of the heavy block twice: once with trials that see it slide, once with
  // a fixture that never lets go and makes none. The held object, the fingers and the sensors
  // must not tell the two apart.
  const Scenario s = heavy_block();
  SimConfig trying;
  trying.release_patience_s = 1e9;
  SimConfig never = trying;
  never.trial_release = false;
  never.release_force_n = 1e9;
  Simulator a(s, trying);
  Simulator b(s, never);
  for (Simulator* sim : {&a, &b}) {
    sim->set_targets(flat_pinch(HandGeometry{}, s.object, 0.4));
    sim->start_move();
  }
  for (int i = 0; i < 2000; ++i) {
    a.step(0.001);
    b.step(0.001);
    if (i % 10 != 0) continue;
    INFO("t " << a.time_s());
    REQUIRE(truth_json_line(a.truth()) == truth_json_line(b.truth()));
    REQUIRE(a.joint_readings().angle_rad == b.joint_readings().angle_rad);
    REQUIRE(a.tactile_frame() == b.tactile_frame());
  }
  CHECK(a.release_trials() > 20);
  CHECK(b.release_trials() == 0);
  CHECK_FALSE(a.truth().released);
  CHECK(a.truth().object_z_mm == s.object.z_mm);
}

TEST_CASE("The hand-over lets go after its patience, and a grip too weak for the weight lets the object slide") {
  const Scenario s = heavy_block();
  const SimConfig config;
  REQUIRE(config.trial_release);
  Simulator sim(s, config);
  sim.set_targets(flat_pinch(HandGeometry{}, s.object, 0.4));
  sim.start_move();
  const auto both_grip = [&](const GroundTruth& t) {
    return t.pads[0].normal_force_n + t.pads[1].normal_force_n >= config.release_force_n &&
           t.pads[2].normal_force_n + t.pads[3].normal_force_n >= config.release_force_n;
  };
  for (int i = 0; i < 3000 && !both_grip(sim.truth()); ++i) sim.step(0.001);
  REQUIRE(both_grip(sim.truth()));
  // From the first grip: the averages' settling, then the patience.
  const double waited_s = until_released(sim, 3.0);
  CHECK(waited_s >= config.release_patience_s);
  CHECK(waited_s < config.release_patience_s + 0.3);
  REQUIRE(sim.truth().released);
  REQUIRE(grasp_force_n(sim.truth()) < carrying_force_n(s.object));
  run(sim, 1.0);
  CHECK(sim.truth().object_z_mm < s.object.z_mm - 2.0);
}

TEST_CASE("Without the trial the hand-over lets go of a heavy object at a touch, as before") {
  const Scenario s = heavy_block();
  SimConfig config;
  config.trial_release = false;
  Simulator sim(s, config);
  sim.set_targets(flat_pinch(HandGeometry{}, s.object, 0.4));
  sim.start_move();
  CHECK(until_released(sim, 1.5) < 0.9);
  CHECK(sim.truth().released);
  CHECK(sim.release_trials() == 0);
}
