// SPDX-License-Identifier: Apache-2.0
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
const ForceBand kBand{1.5, 3.0, 1.0};  // a band around the paper's F_d = 2 N, λ = 1 mm
}

TEST_CASE("eq (15): the grasp force is the mean of the pads", "[strategy]") {
  CHECK(grasp_force(1.0, 3.0) == 2.0);
  CHECK(grasp_force(0.0, 2.0) == 1.0);
}

TEST_CASE("eq (17), sign corrected: too little force closes by λ, too much opens by the release step", "[strategy]") {
  CHECK(distance_change(kBand, 1.0) == -1.0);
  CHECK(distance_change(kBand, 1.5) == -1.0);  // F_k <= F_min
  CHECK(distance_change(kBand, 1.51) == 0.0);
  CHECK(distance_change(kBand, 2.0) == 0.0);
  CHECK(distance_change(kBand, 2.99) == 0.0);
  CHECK(distance_change(kBand, 3.0) == kBand.release_step_mm);  // F_k >= F_max
  CHECK(distance_change(kBand, 10.0) == kBand.release_step_mm);
  CHECK(kBand.release_step_mm < kBand.step_mm);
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

namespace {
const HandGeometry kHand{};
OpposedJoints joints(double p1, double d1, double p2, double d2) {
  return {FingerJoints{deg_to_rad(p1), deg_to_rad(d1)}, FingerJoints{deg_to_rad(p2), deg_to_rad(d2)}};
}
/// Contact points on the pads' curved parts, in Σt.
const std::array<Vec2, kFingers> kPads{Vec2(36.0, 14.9), Vec2(34.0, 14.98)};
Vec2 world(const OpposedJoints& q, int finger, const Vec2& pad) {
  return tip_point_to_world(forward_pose(kHand, finger, q[finger]), pad);
}
}  // namespace

TEST_CASE("orientation: contacts rolling along the pads turn the contact segment, not φ", "[orientation]") {
  OrientationEstimator est;
  const OpposedJoints q = joints(2.0, 8.0, 1.0, 9.0);
  est.reset(forward_poses(kHand, q), kPads);
  // The fingers stand still while the contacts move along the pads: the object has not turned,
  // but the paper's segment has.
  const std::array<Vec2, kFingers> rolled{Vec2(40.0, 14.7), Vec2(30.0, 15.0)};
  est.update(forward_poses(kHand, q), rolled);
  CHECK(est.orientation_rad() == 0.0);
  CHECK(std::abs(est.contact_segment_rad()) > deg_to_rad(1.0));
}

TEST_CASE("orientation: φ is the turn of the segment between the pads' material points", "[orientation]") {
  OrientationEstimator est;
  const OpposedJoints q0 = joints(2.0, 8.0, 1.0, 9.0);
  est.reset(forward_poses(kHand, q0), kPads);
  // Finger 2's distal joint opens a little: its pad point rises, finger 1's stays: counter-clockwise.
  const OpposedJoints q1 = joints(2.0, 8.0, 1.0, 7.0);
  est.update(forward_poses(kHand, q1), kPads);
  const Vec2 before = world(q0, 1, kPads[1]) - world(q0, 0, kPads[0]);
  const Vec2 after = world(q1, 1, kPads[1]) - world(q1, 0, kPads[0]);
  const double expected = std::atan2(after.y(), after.x()) - std::atan2(before.y(), before.x());
  CHECK(expected > 0.0);
  CHECK(est.orientation_rad() == Approx(expected).margin(1e-12));
  CHECK(est.contact_segment_rad() == Approx(expected).margin(1e-12));
}

TEST_CASE("orientation: reading noise telescopes away, and moves without both contacts do not count", "[orientation]") {
  OrientationEstimator est;
  const OpposedJoints q0 = joints(2.0, 8.0, 1.0, 9.0);
  const OpposedJoints q1 = joints(3.0, 5.0, 2.5, 4.0);
  est.reset(forward_poses(kHand, q0), kPads);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, deg_to_rad(0.05));
  // From q0 to q1 in 200 noisy readings, with the same pad points: the sum is the one big step.
  for (int n = 1; n <= 200; ++n) {
    OpposedJoints q{};
    for (int f = 0; f < kFingers; ++f) {
      q[f].proximal_rad =
          q0[f].proximal_rad + (q1[f].proximal_rad - q0[f].proximal_rad) * n / 200.0 + (n < 200 ? noise(rng) : 0.0);
      q[f].distal_rad =
          q0[f].distal_rad + (q1[f].distal_rad - q0[f].distal_rad) * n / 200.0 + (n < 200 ? noise(rng) : 0.0);
    }
    est.update(forward_poses(kHand, q), kPads);
  }
  OrientationEstimator once;
  once.reset(forward_poses(kHand, q0), kPads);
  once.update(forward_poses(kHand, q1), kPads);
  CHECK(est.orientation_rad() == Approx(once.orientation_rad()).margin(1e-9));
  // The fingers go back to q0 with a pad off the object, then stay: nothing more is added.
  est.skip(forward_poses(kHand, q0));
  est.update(forward_poses(kHand, q0), kPads);
  CHECK(est.orientation_rad() == Approx(once.orientation_rad()).margin(1e-9));
}
