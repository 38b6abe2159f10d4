// SPDX-License-Identifier: Apache-2.0
// Texel synthesis: what process_pad() reads back from the synthesised frames.

#include "sim_rig.hpp"

#include "sdh/tactile.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <span>

using Catch::Detail::Approx;
using namespace sdh;
using namespace sdh::sim;
using namespace sdh::sim::test;

namespace {

Contact read_pad(const TactileFrame& frame, int matrix) {
  const HandGeometry hand;
  const PadLayout& layout = matrix_layout(hand, matrix);
  return process_pad(layout, TactileCalibration{},
                     std::span<const std::uint16_t>(frame).subspan(matrix_offset(hand, matrix), layout.texel_count()));
}

/// Lets a synthesiser settle on one load for 0.5 s.
TactileSynth settled(int matrix, double along_mm, double force_n) {
  TactileSynth synth(HandGeometry{}, TactileCalibration{}, TactileConfig{}, 7);
  for (int i = 0; i < 500; ++i) {
    synth.clear_loads();
    synth.add_load(matrix, along_mm, force_n);
    synth.advance(0.001);
  }
  return synth;
}

}  // namespace

TEST_CASE("The DSACON32m frame has six matrices in finger-part order") {
  const HandGeometry hand;
  CHECK(matrix_offset(hand, 1) == 84);
  CHECK(matrix_offset(hand, 5) == 408);
  CHECK(matrix_offset(hand, 5) + matrix_layout(hand, 5).texel_count() == kFrameTexels);
}

TEST_CASE("A synthesised load of 2 N or more reads back with its force and place") {
  // Below that, rows sharing a contact can fall under the 80-count threshold.
  for (double along_mm : {2.0, 9.3, 20.0, 22.1, 31.7, 42.0}) {
    for (double force_n : {2.0, 3.0, 5.0}) {
      CAPTURE(along_mm, force_n);
      const TactileSynth synth = settled(1, along_mm, force_n);
      const Contact c = read_pad(synth.frame(), 1);
      REQUIRE(c.present);
      CHECK(c.force_n == Approx(force_n).epsilon(0.10));
      CHECK(c.along_mm == Approx(along_mm).margin(1.0));
      CHECK(c.across_mm == Approx(0.0).margin(0.3));
      CHECK_FALSE(read_pad(synth.frame(), 5).present);
      CHECK_FALSE(read_pad(synth.frame(), 2).present);  // the thumb stays unloaded
    }
  }
}

TEST_CASE("Texels lag the load and come at the frame rate") {
  TactileSynth synth(HandGeometry{}, TactileCalibration{}, TactileConfig{}, 3);
  const auto peak = [&] { return *std::max_element(synth.frame().begin(), synth.frame().end()); };
  int frames = 0;
  double first_peak = 0.0;
  for (int i = 0; i < 1000; ++i) {
    synth.clear_loads();
    synth.add_load(3, 20.0, 3.0);
    const bool published = synth.advance(0.001);
    if (published && frames == 0) first_peak = peak();
    frames += published ? 1 : 0;
  }
  CHECK(frames == 30);
  // The first frame comes 33 ms after the step, about one time constant (30 ms): 1 − e^(−1.1).
  CHECK(first_peak / peak() == Approx(0.67).margin(0.05));
}

TEST_CASE("Texels saturate near 3500") {
  const TactileSynth synth = settled(3, 20.0, 40.0);
  CHECK(*std::max_element(synth.frame().begin(), synth.frame().end()) == 3500);
  CHECK(read_pad(synth.frame(), 3).saturated > 0);
}

TEST_CASE("In a simulated pinch the pads read the true contact force and place") {
  for (const std::string& name :
       {std::string("plastic_cylinder"), std::string("wood_cylinder"), std::string("plastic_ellipse")}) {
    CAPTURE(name);
    const Scenario s = for_flat_pinch(name);
    Simulator sim(s);
    sim.set_targets(flat_pinch(HandGeometry{}, s.object, 0.8));
    sim.start_move();
    run(sim, 1.5);
    for (int finger = 0; finger < 2; ++finger) {
      CAPTURE(finger);
      const PadTruth& truth = sim.truth().pads[finger * 2 + 1];
      const Contact c = read_pad(sim.tactile_frame(), finger == 0 ? 1 : 5);
      REQUIRE(truth.contact);
      REQUIRE(c.present);
      CHECK(c.force_n == Approx(truth.normal_force_n).epsilon(0.10));
      CHECK(c.along_mm == Approx(truth.along_mm).margin(1.0));
    }
  }
}

TEST_CASE("A box pressing on the pad's joint end reads in the first row") {
  // Its flat side bears on the flat part's lower edge (the fingertip yields about the distal
  // joint); texel centres stop 1.7 mm from the end, so the barycenter cannot go lower.
  const Scenario s = for_flat_pinch("wood_block");
  Simulator sim(s);
  sim.set_targets(flat_pinch(HandGeometry{}, s.object, 0.8));
  sim.start_move();
  run(sim, 1.5);
  const PadTruth& truth = sim.truth().pads[1];
  const Contact c = read_pad(sim.tactile_frame(), 1);
  REQUIRE(c.present);
  CHECK(truth.along_mm < 1.0);
  CHECK(c.along_mm < 3.4);
  CHECK(c.force_n == Approx(truth.normal_force_n).epsilon(0.10));
}

TEST_CASE("A synthesised load on a proximal pad reads back with its force and place") {
  // The proximal pads are 14 full rows (47.6 mm); matrices 0 and 4 are fingers 0 and 2.
  for (int matrix : {0, 4}) {
    for (double along_mm : {2.0, 10.0, 23.8, 35.1, 45.5}) {
      for (double force_n : {2.0, 5.0}) {
        CAPTURE(matrix, along_mm, force_n);
        const TactileSynth synth = settled(matrix, along_mm, force_n);
        const Contact c = read_pad(synth.frame(), matrix);
        REQUIRE(c.present);
        CHECK(c.force_n == Approx(force_n).epsilon(0.10));
        CHECK(c.along_mm == Approx(along_mm).margin(1.0));
        CHECK(c.across_mm == Approx(0.0).margin(0.3));
        CHECK_FALSE(read_pad(synth.frame(), matrix + 1).present);  // its own finger's fingertip
        CHECK_FALSE(read_pad(synth.frame(), 4 - matrix).present);  // the other finger's proximal pad
      }
    }
  }
}

namespace {

/// A cylinder pressed between the two proximal pads: links upright (their pads' surfaces
/// vertical, 12 mm inside each link's axis, so 42 mm apart), distal links straight on, the
/// cylinder `squeeze_mm` wider on each side and centred `centre_z_mm` up, where it touches the
/// pads on their surface's joint-end side `centre_z_mm` − 24 mm along.
Scenario cylinder_between_proximal_pads(double centre_z_mm, double squeeze_mm) {
  const ProximalPadShape pad;
  Scenario s = shipped("plastic_cylinder");
  s.object.radius_mm = 0.5 * HandGeometry{}.base_distance_mm - pad.surface_x_mm + squeeze_mm;
  s.object.x_mm = 0.5 * HandGeometry{}.base_distance_mm;
  s.object.z_mm = centre_z_mm;
  return s;
}

}  // namespace

TEST_CASE("In a simulated proximal pinch the proximal pads read the true contact force and place") {
  const ProximalPadShape pad;
  for (double centre_z_mm : {38.0, 54.0}) {
    CAPTURE(centre_z_mm);
    Simulator sim(cylinder_between_proximal_pads(centre_z_mm, 0.25));
    sim.set_targets({deg_to_rad(90.0), 0.0, 0.0, 0.0, 0.0, 0.0, 0.0});
    sim.start_move();
    run(sim, 1.5);
    REQUIRE(sim.truth().released);
    REQUIRE_FALSE(sim.truth().dropped);
    for (int finger = 0; finger < 2; ++finger) {
      CAPTURE(finger);
      const PadTruth& truth = sim.truth().pads[finger * 2];
      const int matrix = finger == 0 ? 0 : 4;
      const Contact c = read_pad(sim.tactile_frame(), matrix);
      REQUIRE(truth.contact);
      REQUIRE(c.present);
      CHECK(truth.normal_force_n > 2.0);  // where the fingertip tests read back reliably too
      CHECK(c.force_n == Approx(truth.normal_force_n).epsilon(0.10));
      CHECK(c.along_mm == Approx(truth.along_mm).margin(1.0));
      // The truth itself where the geometry puts it: level with the cylinder's centre.
      CHECK(truth.along_mm == Approx(centre_z_mm - pad.start_z_mm).margin(1.0));
      CHECK_FALSE(sim.truth().pads[finger * 2 + 1].contact);
      CHECK_FALSE(read_pad(sim.tactile_frame(), matrix + 1).present);
    }
  }
}

TEST_CASE("A matrix's gain scales what it reads, and saturation still comes at 3500") {
  TactileConfig config;
  config.gain[1] = 0.7;
  TactileSynth synth(HandGeometry{}, TactileCalibration{}, config, 7);
  for (int i = 0; i < 500; ++i) {
    synth.clear_loads();
    synth.add_load(1, 9.3, 3.0);
    synth.add_load(5, 9.3, 3.0);
    synth.advance(0.001);
  }
  const Contact scaled = read_pad(synth.frame(), 1);
  const Contact nominal = read_pad(synth.frame(), 5);
  REQUIRE(scaled.present);
  REQUIRE(nominal.present);
  CHECK(scaled.force_n == Approx(0.7 * nominal.force_n).epsilon(0.02));

  config.gain[1] = 4.0;
  TactileSynth hot(HandGeometry{}, TactileCalibration{}, config, 7);
  for (int i = 0; i < 500; ++i) {
    hot.clear_loads();
    hot.add_load(1, 9.3, 10.0);
    hot.advance(0.001);
  }
  CHECK(read_pad(hot.frame(), 1).saturated > 0);
}

TEST_CASE("A weight on a fingertip pad reads back through the pad's own scale, and is in the truth") {
  // As sdh-sim --pad-scale 0=0.7 --pad-load 0=1.962 --pad-load 2=2.943: 200 g and 300 g on
  // pads facing up, the fingers open and nothing grasped.
  SimConfig config;
  config.tactile.gain[1] = 0.7;
  config.pad_load_n = {1.962, 2.943};
  Simulator sim(shipped("wood_block"), config);
  run(sim, 0.5);
  const GroundTruth& truth = sim.truth();
  for (int finger = 0; finger < 2; ++finger) {
    CAPTURE(finger);
    const PadTruth& pad = truth.pads[finger * 2 + 1];
    CHECK(pad.contact);
    CHECK(pad.normal_force_n == Approx(config.pad_load_n[finger]));
    CHECK(pad.along_mm == Approx(8.5));
    CHECK_FALSE(truth.pads[finger * 2].contact);  // the proximal pads carry nothing
  }
  const Contact c0 = read_pad(sim.tactile_frame(), 1);
  const Contact c2 = read_pad(sim.tactile_frame(), 5);
  REQUIRE(c0.present);
  REQUIRE(c2.present);
  // Spread over three rows, the weight's texels stay clear of the threshold and of saturation.
  CHECK(c0.force_n == Approx(0.7 * 1.962).epsilon(0.03));
  CHECK(c2.force_n == Approx(2.943).epsilon(0.03));
  CHECK(c0.saturated == 0);
  CHECK(c2.saturated == 0);
  CHECK(c0.along_mm == Approx(8.5).margin(0.5));
  CHECK(c0.texels >= 6);
  // A weight on a pad is no grip: the hand-over fixture keeps the object, which nothing touches.
  CHECK_FALSE(truth.released);
  CHECK_FALSE(truth.dropped);
}
