// SPDX-License-Identifier: Apache-2.0
// S_G: the friction check from vectors, cross-checked against eqs (25)-(27) on the flat part.
#include "sdh/friction.hpp"
#include "sdh/kinematics.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

using namespace sdh;
using Catch::Detail::Approx;

namespace {
constexpr double kMu = 0.4;  // the paper's worst case: α = atan 0.4 = 21.80°
Vec2 unit(double deg) { return {std::cos(deg_to_rad(deg)), std::sin(deg_to_rad(deg))}; }
}  // namespace

TEST_CASE("pads facing each other across a horizontal segment hold", "[friction]") {
  const FrictionCheck c = check_friction({Vec2(10, 100), Vec2(40, 100)}, {unit(0), unit(180)}, kMu);
  CHECK(c.holds);
  CHECK(c.normal_angle_rad[0] == Approx(0.0).margin(1e-12));
  CHECK(c.normal_angle_rad[1] == Approx(0.0).margin(1e-12));
  CHECK(rad_to_deg(c.cone_half_angle_rad) == Approx(21.801409));
}

TEST_CASE("a segment tilted against the normals holds up to atan(mu)", "[friction]") {
  for (double tilt : {-21.7, -10.0, 0.0, 15.0, 21.7}) {
    const Vec2 p1(0, 0), p2 = 30.0 * unit(tilt);
    CHECK(check_friction({p1, p2}, {unit(0), unit(180)}, kMu).holds);
  }
  for (double tilt : {-21.9, -30.0, 21.9, 45.0, 90.0}) {
    const Vec2 p1(0, 0), p2 = 30.0 * unit(tilt);
    const FrictionCheck c = check_friction({p1, p2}, {unit(0), unit(180)}, kMu);
    CHECK_FALSE(c.holds);
    CHECK(rad_to_deg(c.normal_angle_rad[0]) == Approx(std::abs(tilt)));
  }
}

TEST_CASE("either contact alone can break the grasp", "[friction]") {
  const Vec2 p1(0, 0), p2(30, 0);
  CHECK_FALSE(check_friction({p1, p2}, {unit(25), unit(180)}, kMu).holds);
  CHECK_FALSE(check_friction({p1, p2}, {unit(0), unit(155)}, kMu).holds);
  CHECK(check_friction({p1, p2}, {unit(20), unit(200)}, kMu).holds);
  // A normal pointing away from the other contact never holds.
  CHECK_FALSE(check_friction({p1, p2}, {unit(180), unit(180)}, kMu).holds);
  // Coincident contacts cannot squeeze anything.
  CHECK_FALSE(check_friction({p1, p1}, {unit(0), unit(180)}, kMu).holds);
}

TEST_CASE("on the flat part the vector check agrees with eqs (25)-(27)", "[friction]") {
  const HandGeometry hand{};
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> prox(-0.6, 0.6), dist(-0.6, 0.6), along(0.0, 15.9);
  int compared = 0, holding = 0;
  for (int n = 0; n < 20000; ++n) {
    const OpposedJoints q{FingerJoints{prox(rng), dist(rng)}, FingerJoints{prox(rng), dist(rng)}};
    std::array<Vec2, 2> point, normal;
    std::array<VirtualLink, 2> link;
    std::array<Vec2, 2> joint;
    for (int i = 0; i < 2; ++i) {
      const PadPoint pad = pad_point(hand.tip_pad, along(rng));
      const FingerPose pose = forward_pose(hand, i, q[i]);
      point[i] = tip_point_to_world(pose, pad.position_mm);
      normal[i] = tip_direction_to_world(pose, pad.normal);
      link[i] = virtual_link(pad.position_mm);
      joint[i] = pose.distal_joint_mm;
    }
    const FrictionCheck check = check_friction(point, normal, kMu);
    // The triangle's angle at P_i stops being ω + (π/2 − φ) once that exceeds π (a reflex
    // angle), which needs β above about 50°; compare within 30° of the normal, where the cone
    // edge (21.8°) lies.
    if (check.normal_angle_rad[0] > deg_to_rad(30) || check.normal_angle_rad[1] > deg_to_rad(30)) continue;
    const double d = (point[1] - point[0]).norm();
    const double alpha = std::atan(kMu);
    bool eq25 = true;
    for (int i = 0; i < 2; ++i) {
      const int j = 1 - i;
      const double omega = flat_contact_omega(link[i], (point[j] - joint[i]).norm(), d);
      REQUIRE(std::abs(omega - std::numbers::pi / 2) == Approx(check.normal_angle_rad[i]).margin(1e-9));
      eq25 = eq25 && omega > std::numbers::pi / 2 - alpha && omega < std::numbers::pi / 2 + alpha;
    }
    REQUIRE(eq25 == check.holds);
    ++compared;
    holding += check.holds;
  }
  CHECK(compared > 2000);
  CHECK(holding > 200);
}
