// SPDX-License-Identifier: Apache-2.0
// Ground truth: contacts, slip and the fall, and its JSON line. (The simulator's speed is a
// benchmark: bench/sim_bench.cpp.)

#include "sim_rig.hpp"

#include <catch2/catch.hpp>

#include <algorithm>

using Catch::Detail::Approx;
using namespace sdh;
using namespace sdh::sim;
using namespace sdh::sim::test;

TEST_CASE("Ground truth is written as one JSON line in a fixed format") {
  GroundTruth t;
  t.time_s = 1.5;
  t.object_x_mm = 33.0;
  t.object_z_mm = 112.25;
  t.pads[1] = {true, 2.0, 0.25, 18.0, 110.0, 8.0, 0.5, 1.75};
  const std::string line = truth_json_line(t);
  CHECK(line.rfind("{\"t_s\":1.5000,\"x_mm\":33.000,\"z_mm\":112.250,\"angle_rad\":0.00000,"
                   "\"released\":false,\"dropped\":false,\"dropped_at_s\":-1.0000,\"pads\":[",
                   0) == 0);
  CHECK(line.find("{\"contact\":true,\"normal_n\":2.0000,\"tangential_n\":0.2500,\"x_mm\":18.000,"
                  "\"z_mm\":110.000,\"along_mm\":8.000,\"slip_mm_s\":0.500,\"sustained_n\":1.7500}") !=
        std::string::npos);
  CHECK(std::count(line.begin(), line.end(), '\n') == 1);
  CHECK(line.back() == '\n');
  CHECK(std::count(line.begin(), line.end(), '{') == 5);
}

TEST_CASE("The truth reports contacts on the fingertips, slip while the object falls") {
  const Scenario s = for_flat_pinch("plastic_cylinder");
  Simulator sim(s);
  sim.set_targets(flat_pinch(HandGeometry{}, s.object, 0.8));
  sim.start_move();
  run(sim, 1.5);
  const GroundTruth& held = sim.truth();
  REQUIRE(held.pads[1].contact);
  REQUIRE(held.pads[3].contact);
  CHECK_FALSE(held.pads[0].contact);
  // Finger 0's contact is on its right side of the object, finger 2's on the left.
  CHECK(held.pads[1].point_x_mm == Approx(33.0 - s.object.radius_mm).margin(0.3));
  CHECK(held.pads[3].point_x_mm == Approx(33.0 + s.object.radius_mm).margin(0.3));
  CHECK(held.pads[1].slip_mm_s < 0.1);
  // Held still, the sustained force has caught up with the force.
  CHECK(held.pads[1].sustained_force_n == Approx(held.pads[1].normal_force_n).epsilon(0.05));
  // Friction carries most of the weight (the yielding fingertips tilt a little, so the normal
  // forces carry some of it), each within its cone.
  const double weight_n = s.object.mass_kg * 9.81;
  const double friction_n = held.pads[1].tangential_force_n + held.pads[3].tangential_force_n;
  CHECK(friction_n > 0.6 * weight_n);
  CHECK(friction_n < 1.05 * weight_n);
  for (int pad : {1, 3}) CHECK(held.pads[pad].tangential_force_n < s.object.mu_true * held.pads[pad].normal_force_n);
  // Loosen the grip until it slides.
  sim.set_targets(flat_pinch(HandGeometry{}, s.object, 0.02));
  sim.start_move();
  double max_slip = 0.0;
  for (int i = 0; i < 100 && !sim.truth().dropped; ++i) {
    sim.step(0.01);
    max_slip = std::max(max_slip, sim.truth().pads[1].slip_mm_s);
  }
  CHECK(max_slip > 5.0);
  CHECK(sim.truth().dropped);
  CHECK(sim.truth().dropped_at_s > 1.5);
}

TEST_CASE("The sustained force follows the force with a 10 ms time constant, ignoring one-step peaks") {
  const Scenario s = for_flat_pinch("plastic_cylinder");
  Simulator sim(s);
  sim.set_targets(flat_pinch(HandGeometry{}, s.object, 0.8));
  sim.start_move();
  // The most the pads bear, step by step and sustained, over the closing and the hold.
  double peak_n = 0.0;
  double sustained_peak_n = 0.0;
  bool touched = false;
  for (int i = 0; i < 1500; ++i) {
    sim.step(0.001);
    const PadTruth& pad = sim.truth().pads[1];
    peak_n = std::max(peak_n, pad.normal_force_n);
    sustained_peak_n = std::max(sustained_peak_n, pad.sustained_force_n);
    CHECK(pad.sustained_force_n >= 0.0);
    if (!touched && pad.normal_force_n > 0.5) {
      touched = true;
      CHECK(pad.sustained_force_n < pad.normal_force_n);  // the touch shows in it late
    }
  }
  REQUIRE(touched);
  CHECK(sustained_peak_n <= peak_n);
  CHECK(sustained_peak_n > 0.5 * sim.truth().pads[1].normal_force_n);
}
