// SPDX-License-Identifier: Apache-2.0
// SDH2 axis angles (firmware degrees) to the planar model and back.
#include "sdh/sdh_axes.hpp"

#include <catch2/catch.hpp>

using namespace sdh;
using Catch::Detail::Approx;

TEST_CASE("axes 1,2 are finger 1 and axes 5,6 finger 2, in radians, no offsets", "[sdh_axes]") {
  const SdhAxesDeg axes{90.0, -10.0, 20.0, 33.0, 44.0, 15.0, -30.0};
  const OpposedJoints q = planar_from_axes_deg(axes);
  CHECK(q[0].proximal_rad == Approx(deg_to_rad(-10.0)));
  CHECK(q[0].distal_rad == Approx(deg_to_rad(20.0)));
  CHECK(q[1].proximal_rad == Approx(deg_to_rad(15.0)));
  CHECK(q[1].distal_rad == Approx(deg_to_rad(-30.0)));
}

TEST_CASE("writing targets touches only the four modelled axes", "[sdh_axes]") {
  SdhAxesDeg axes{90.0, 0.0, 0.0, 7.0, 8.0, 0.0, 0.0};
  axes_deg_from_planar(
      {FingerJoints{deg_to_rad(12.5), deg_to_rad(-3.0)}, FingerJoints{deg_to_rad(-4.0), deg_to_rad(60.0)}}, axes);
  CHECK(axes[0] == 90.0);
  CHECK(axes[1] == Approx(12.5));
  CHECK(axes[2] == Approx(-3.0));
  CHECK(axes[3] == 7.0);
  CHECK(axes[4] == 8.0);
  CHECK(axes[5] == Approx(-4.0));
  CHECK(axes[6] == Approx(60.0));
  const OpposedJoints back = planar_from_axes_deg(axes);
  CHECK(rad_to_deg(back[1].distal_rad) == Approx(60.0));
}
