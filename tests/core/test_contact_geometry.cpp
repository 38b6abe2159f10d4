// SPDX-License-Identifier: Apache-2.0
// Paper eqs (1)–(4): barycenter along the pad → contact point, normal, virtual link.
#include "sdh/contact_geometry.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace sdh;
using Catch::Detail::Approx;

namespace {
const FingertipPadShape kPad{};
}

TEST_CASE("flat part: eq (1) first case and eq (2) height 15 mm", "[contact_geometry]") {
  for (double c = 0.0; c < 16.0; c += 0.5) {
    const PadPoint p = pad_point(kPad, c);
    CHECK_FALSE(p.on_arc);
    CHECK(p.position_mm.x() == Approx(17.5 + c));
    CHECK(p.position_mm.y() == Approx(15.0));
    CHECK(p.normal.x() == 0.0);
    CHECK(p.normal.y() == 1.0);
  }
}

TEST_CASE("arc: eq (1) second case, and eq (2)'s root form of the height", "[contact_geometry]") {
  for (double c = 16.0; c <= 44.2; c += 0.7) {
    const PadPoint p = pad_point(kPad, c);
    CHECK(p.on_arc);
    const double x = 33.5 + 60.0 * std::sin((c - 16.0) / 60.0);
    CHECK(p.position_mm.x() == Approx(x).margin(1e-12));
    CHECK(p.position_mm.y() == Approx(-45.0 + std::sqrt(60.0 * 60.0 - (x - 33.5) * (x - 33.5))).margin(1e-9));
    // Radial from K = (33.5, -45), unit length.
    const Vec2 radial = (p.position_mm - Vec2(33.5, -45.0)) / 60.0;
    CHECK((p.normal - radial).norm() < 1e-12);
  }
}

TEST_CASE("the far end of the pad, 44.2 mm along it", "[contact_geometry]") {
  const PadPoint p = pad_point(kPad, 44.2);
  // 28.2 mm of arc at R60 is 0.47 rad: x = 33.5 + 60 sin 0.47, y = -45 + 60 cos 0.47.
  CHECK(p.position_mm.x() == Approx(60.67318).margin(1e-4));
  CHECK(p.position_mm.y() == Approx(8.49410).margin(1e-4));
}

TEST_CASE("surface and normal are continuous where the arc meets the flat part", "[contact_geometry]") {
  const PadPoint before = pad_point(kPad, 16.0 - 1e-9);
  const PadPoint after = pad_point(kPad, 16.0);
  CHECK((before.position_mm - after.position_mm).norm() < 1e-8);
  CHECK((before.normal - after.normal).norm() < 1e-8);
}

TEST_CASE("the normal is perpendicular to the surface and c_x is arc length", "[contact_geometry]") {
  for (double c = 0.2; c < 44.0; c += 0.9) {
    const double h = 1e-5;
    const Vec2 tangent = (pad_point(kPad, c + h).position_mm - pad_point(kPad, c - h).position_mm) / (2 * h);
    CHECK(tangent.norm() == Approx(1.0).margin(1e-6));  // moving 1 mm along c_x moves 1 mm on the surface
    CHECK(std::abs(tangent.dot(pad_point(kPad, c).normal)) < 1e-6);
    // The normal points away from the distal link axis, towards the object.
    CHECK(pad_point(kPad, c).normal.y() > 0.0);
  }
}

TEST_CASE("virtual link: eqs (3) and (4)", "[contact_geometry]") {
  for (double c = 0.0; c <= 44.2; c += 1.1) {
    const Vec2 p = pad_point(kPad, c).position_mm;
    const VirtualLink link = virtual_link(p);
    CHECK(link.length_mm == Approx(std::sqrt(p.x() * p.x() + p.y() * p.y())));
    CHECK(link.angle_rad == Approx(std::atan(p.x() / p.y())));  // P'y > 0 all over the pad
    CHECK(link.length_mm * std::sin(link.angle_rad) == Approx(p.x()));
    CHECK(link.length_mm * std::cos(link.angle_rad) == Approx(p.y()));
  }
}
