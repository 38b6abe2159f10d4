// Eqs (15)-(24): grasp force, distance regulation, next contact points; and the orientation.
#include "sdh/orientation.hpp"
#include "sdh/params.hpp"
#include "sdh/strategy.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <random>

using namespace sdh;
using Catch::Detail::Approx;

namespace {
const ForceBand kBand{1.5, 3.0, 1.0};  // the defaults around the paper's F_d = 2 N, λ = 1 mm
}

TEST_CASE("eq (15): the grasp force is the mean of the pads", "[strategy]") {
  CHECK(grasp_force(1.0, 3.0) == 2.0);
  CHECK(grasp_force(0.0, 2.0) == 1.0);
}

TEST_CASE("eq (17), sign corrected: too little force closes, too much opens", "[strategy]") {
  CHECK(distance_change(kBand, 1.0) == -1.0);
  CHECK(distance_change(kBand, 1.5) == -1.0);  // F_k <= F_min
  CHECK(distance_change(kBand, 1.51) == 0.0);
  CHECK(distance_change(kBand, 2.0) == 0.0);
  CHECK(distance_change(kBand, 2.99) == 0.0);
  CHECK(distance_change(kBand, 3.0) == 1.0);   // F_k >= F_max
  CHECK(distance_change(kBand, 10.0) == 1.0);
}

TEST_CASE("the paper's operating point: one step from a horizontal grasp", "[strategy]") {
  // P1 and P2 26 mm apart, force below F_min: d_{k+1} = 25 mm, turned by Δφ = 0.25°.
  const Vec2 p1(20.0, 100.0), p2(46.0, 100.0);
  const double d_next = 26.0 + distance_change(kBand, 1.2);
  REQUIRE(d_next == 25.0);
  const double dphi = deg_to_rad(0.25);
  const auto next = next_contact_points(p1, p2, d_next, dphi);
  // Eqs (19)-(24) as printed, with C_k the midpoint and φ = 0.
  const double cx = (46.0 - 20.0) / 2 + 20.0, cz = 100.0;
  CHECK(next[0].x() == Approx(cx - 12.5 * std::cos(dphi)));
  CHECK(next[0].y() == Approx(cz - 12.5 * std::sin(dphi)));
  CHECK(next[1].x() == Approx(cx + 12.5 * std::cos(dphi)));
  CHECK(next[1].y() == Approx(cz + 12.5 * std::sin(dphi)));
  CHECK(next[0].x() == Approx(20.50012).margin(1e-5));
  CHECK(next[0].y() == Approx(99.94546).margin(1e-5));
}

TEST_CASE("next contact points: distance, centre and angle, for any grasp", "[strategy]") {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> coord(-50.0, 150.0), dist(5.0, 90.0), turn(-0.1, 0.1);
  for (int n = 0; n < 10000; ++n) {
    const Vec2 p1(coord(rng), coord(rng)), p2(coord(rng), coord(rng));
    if ((p2 - p1).norm() < 1e-3) continue;
    const double d = dist(rng), dphi = turn(rng);
    const auto next = next_contact_points(p1, p2, d, dphi);
    REQUIRE((next[1] - next[0]).norm() == Approx(d));
    REQUIRE(((next[0] + next[1]) / 2 - (p1 + p2) / 2).norm() < 1e-9);
    const double turned = std::remainder(segment_angle(next[0], next[1]) - segment_angle(p1, p2), 2 * std::numbers::pi);
    REQUIRE(turned == Approx(dphi).margin(1e-9));
  }
}

TEST_CASE("orientation: the segment's turn since the grasp, counter-clockwise positive", "[orientation]") {
  OrientationEstimator est;
  const Vec2 p1(10.0, 90.0), p2(50.0, 96.0);
  est.reset(p1, p2);
  CHECK(est.estimate(p1, p2) == 0.0);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> angle(-3.0, 3.0), shift(-20.0, 20.0);
  for (int n = 0; n < 1000; ++n) {
    const double a = angle(rng);
    const Vec2 c = (p1 + p2) / 2, t(shift(rng), shift(rng));
    const Eigen::Rotation2Dd rot(a);
    // Rotating about any point and shifting changes the estimate by exactly the rotation.
    REQUIRE(est.estimate(rot * (p1 - c) + c + t, rot * (p2 - c) + c + t) == Approx(a).margin(1e-12));
  }
  // Clockwise as seen with finger 1 on the left: P2 goes down, the estimate goes negative.
  CHECK(est.estimate(p1, p2 - Vec2(0.0, 1.0)) < 0.0);
}

TEST_CASE("orientation wraps around at half a turn", "[orientation]") {
  OrientationEstimator est;
  est.reset(Vec2(0, 0), Vec2(-1, 0.01));  // nearly +pi
  CHECK(std::abs(est.estimate(Vec2(0, 0), Vec2(-1, -0.01))) < 0.03);
}
