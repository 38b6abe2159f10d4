// SPDX-License-Identifier: Apache-2.0
// The emulator's hand agrees with the core's geometry: a contact MuJoCo finds on a pad is where
// sdh::forward_contact puts that pad point for the same joint angles.

#include "sim_rig.hpp"

#include "sdh/contact_geometry.hpp"
#include "sdh/kinematics.hpp"
#include "sdh/tactile.hpp"

#include <catch2/catch.hpp>

#include <span>

using Catch::Detail::Approx;
using namespace sdh;
using namespace sdh::sim;
using namespace sdh::sim::test;

TEST_CASE("Simulated fingertip contacts lie where the core's kinematics put them") {
  const HandGeometry hand;
  const double radius_mm = shipped("plastic_cylinder").object.radius_mm;
  // Contacts on the flat part, the fingertips upright and tilted either way.
  for (double tilt_deg : {0.0, 10.0, -12.0}) {
    CAPTURE(tilt_deg);
    Scenario s = shipped("plastic_cylinder");
    const TiltedPinch pinch = tilted_pinch(hand, radius_mm, deg_to_rad(tilt_deg), 0.8);
    s.object.z_mm = pinch.object_z_mm;
    Simulator sim(s);
    sim.set_targets(pinch.targets_rad);
    sim.start_move();
    run(sim, 1.5);
    REQUIRE(sim.truth().released);
    const JointReadings r = sim.joint_readings();
    for (int finger = 0; finger < 2; ++finger) {
      CAPTURE(finger);
      const PadTruth& t = sim.truth().pads[finger * 2 + 1];
      REQUIRE(t.contact);
      const Vec2 world = core_contact_point(hand, r, finger, t.along_mm);
      // The capsule chords sag 0.03 mm inside the arc; contacts sit within MuJoCo's penetration.
      CHECK(world.x() == Approx(t.point_x_mm).margin(0.15));
      CHECK(world.y() == Approx(t.point_z_mm).margin(0.15));
    }
  }
}

TEST_CASE("A box touched by the fingertips' arcs: contacts where the core puts them, read by the pads") {
  const HandGeometry hand;
  for (double bend_deg : {8.0, 15.0, 22.0}) {
    CAPTURE(bend_deg);
    Scenario s = shipped("wood_block");
    const double bend_rad = deg_to_rad(bend_deg);
    const TiltedPinch pinch = arc_pinch(hand, 0.5 * s.object.width_mm, bend_rad, 0.8);
    s.object.z_mm = pinch.object_z_mm;
    Simulator sim(s);
    sim.set_targets(pinch.targets_rad);
    sim.start_move();
    run(sim, 1.5);
    REQUIRE(sim.truth().released);
    const JointReadings r = sim.joint_readings();
    for (int finger = 0; finger < 2; ++finger) {
      CAPTURE(finger);
      const PadTruth& t = sim.truth().pads[finger * 2 + 1];
      REQUIRE(t.contact);
      // On the arc, about where its normal is horizontal (the fingertip yields a little).
      CHECK(t.along_mm == Approx(hand.tip_pad.flat_length_mm + hand.tip_pad.arc_radius_mm * bend_rad).margin(2.0));
      const Vec2 world = core_contact_point(hand, r, finger, t.along_mm);
      CHECK(world.x() == Approx(t.point_x_mm).margin(0.15));
      CHECK(world.y() == Approx(t.point_z_mm).margin(0.15));
      const PadLayout& layout = hand.distal_pad;
      const int matrix = finger == 0 ? 1 : 5;
      const Contact c = process_pad(layout, TactileCalibration{},
                                    std::span<const std::uint16_t>(sim.tactile_frame())
                                        .subspan(matrix_offset(hand, matrix), layout.texel_count()));
      REQUIRE(c.present);
      CHECK(c.force_n == Approx(t.normal_force_n).epsilon(0.10));
      CHECK(c.along_mm == Approx(t.along_mm).margin(1.0));
    }
  }
}
