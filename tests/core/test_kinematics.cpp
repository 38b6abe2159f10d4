// SPDX-License-Identifier: Apache-2.0
// Forward and inverse kinematics of the opposed fingers in the firmware's convention.
#include "sdh/kinematics.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

using namespace sdh;
using Catch::Detail::Approx;

namespace {
const HandGeometry kHand{};
constexpr double kPi = std::numbers::pi;

VirtualLink link_at(double along_mm) { return virtual_link(pad_point(kHand.tip_pad, along_mm).position_mm); }
}  // namespace

TEST_CASE("fingertip position agrees with Schunk's published finger kinematics", "[kinematics]") {
  // SDHLibrary's fingertip: r = l1 sin b + l2 sin(b + c), z = l1 cos b + l2 cos(b + c) above the
  // base joint; at axis 0 = 90° finger 0's tip is r inwards of its base, finger 2's likewise.
  const Vec2 tip_in_tip_frame(68.5, 0.0);
  for (double b = -90; b <= 90; b += 15) {
    for (double c = -90; c <= 90; c += 15) {
      const double br = deg_to_rad(b), cr = deg_to_rad(c);
      const double r = 86.5 * std::sin(br) + 68.5 * std::sin(br + cr);
      const double z = 86.5 * std::cos(br) + 68.5 * std::cos(br + cr);
      const FingerJoints q{br, cr};
      const Vec2 tip0 = tip_point_to_world(forward_pose(kHand, 0, q), tip_in_tip_frame);
      const Vec2 tip1 = tip_point_to_world(forward_pose(kHand, 1, q), tip_in_tip_frame);
      CHECK(tip0.x() == Approx(r).margin(1e-9));
      CHECK(tip0.y() == Approx(z).margin(1e-9));
      CHECK(tip1.x() == Approx(66.0 - r).margin(1e-9));
      CHECK(tip1.y() == Approx(z).margin(1e-9));
    }
  }
}

TEST_CASE("the paper's eqs (5)-(8) are this FK with angles measured from the horizontal", "[kinematics]") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-kPi / 2, kPi / 2), along(0.0, 44.2);
  for (int n = 0; n < 2000; ++n) {
    const FingerJoints q0{angle(rng), angle(rng)}, q1{angle(rng), angle(rng)};
    const VirtualLink l0 = link_at(along(rng)), l1 = link_at(along(rng));
    const double t1 = kPi / 2 - q0.proximal_rad, t2 = kPi / 2 - q0.distal_rad;
    const double t5 = kPi / 2 - q1.proximal_rad, t6 = kPi / 2 - q1.distal_rad;
    const Vec2 p1 = forward_contact(kHand, 0, q0, l0);
    const Vec2 p2 = forward_contact(kHand, 1, q1, l1);
    CHECK(p1.x() == Approx(86.5 * std::cos(t1) - l0.length_mm * std::cos(t1 + t2 + l0.angle_rad)).margin(1e-9));
    CHECK(p1.y() == Approx(86.5 * std::sin(t1) - l0.length_mm * std::sin(t1 + t2 + l0.angle_rad)).margin(1e-9));
    CHECK(p2.x() == Approx(66 - (86.5 * std::cos(t5) - l1.length_mm * std::cos(t5 + t6 + l1.angle_rad))).margin(1e-9));
    CHECK(p2.y() == Approx(86.5 * std::sin(t5) - l1.length_mm * std::sin(t5 + t6 + l1.angle_rad)).margin(1e-9));
  }
}

TEST_CASE("IK(FK(q)) = q over a dense grid of the opposed workspace", "[kinematics]") {
  int checked = 0;
  for (double along = 0.0; along <= 44.2; along += 2.21) {
    const VirtualLink link = link_at(along);
    const double psi = kPi / 2 - link.angle_rad;
    for (double p = -89.25; p <= 89.25; p += 1.5) {
      for (double d = -89.25; d <= 89.25; d += 1.5) {
        const FingerJoints q{deg_to_rad(p), deg_to_rad(d)};
        // The other elbow (e < 0) is not an opposed grasp, and at e = 0 the two meet.
        if (q.distal_rad + psi < deg_to_rad(0.5)) continue;
        for (int finger = 0; finger < kFingers; ++finger) {
          const IkSolution ik = inverse_contact(kHand, finger, forward_contact(kHand, finger, q, link), link);
          REQUIRE(ik.status == IkStatus::ok);
          REQUIRE(ik.joints.proximal_rad == Approx(q.proximal_rad).margin(1e-9));
          REQUIRE(ik.joints.distal_rad == Approx(q.distal_rad).margin(1e-9));
          ++checked;
        }
      }
    }
  }
  CHECK(checked > 200000);
}

TEST_CASE("FK(IK(P)) = P within 1e-9 mm for random targets and contacts", "[kinematics]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> x(-120.0, 190.0), z(-120.0, 200.0), along(0.0, 44.2);
  int solved = 0, unreachable = 0, limited = 0;
  for (int n = 0; n < 100000; ++n) {
    const int finger = n % 2;
    const Vec2 target(x(rng), z(rng));
    const VirtualLink link = link_at(along(rng));
    const IkSolution ik = inverse_contact(kHand, finger, target, link);
    if (ik.status == IkStatus::out_of_reach) {
      // Reported only when the target is genuinely outside the annulus the two links sweep.
      const double reach = world_to_finger_point(kHand, finger, target).norm();
      CHECK((reach > 86.5 + link.length_mm - 1e-9 || reach < std::abs(86.5 - link.length_mm) + 1e-9));
      ++unreachable;
      continue;
    }
    const Vec2 reached = forward_contact(kHand, finger, ik.joints, link);
    REQUIRE((reached - target).norm() < 1e-9);
    CHECK(ik.joints.distal_rad + kPi / 2 - link.angle_rad >= 0.0);  // the opposed elbow
    if (ik.status == IkStatus::ok) {
      CHECK(within_joint_limits(kHand, ik.joints));
      ++solved;
    } else {
      CHECK_FALSE(within_joint_limits(kHand, ik.joints));
      ++limited;
    }
  }
  CHECK(solved > 10000);
  CHECK(unreachable > 1000);
  CHECK(limited > 1000);
}

TEST_CASE("unreachable targets are reported, never clamped", "[kinematics]") {
  const VirtualLink link = link_at(8.0);
  SECTION("too far") {
    const IkSolution ik = inverse_contact(kHand, 0, Vec2(0.0, 86.5 + link.length_mm + 0.01), link);
    CHECK(ik.status == IkStatus::out_of_reach);
  }
  SECTION("too close to the base") {
    const IkSolution ik = inverse_contact(kHand, 1, Vec2(66.0, 5.0), link);
    CHECK(ik.status == IkStatus::out_of_reach);
  }
  SECTION("reachable only beyond a joint limit: the true angles come back, flagged") {
    const FingerJoints beyond{deg_to_rad(100.0), deg_to_rad(10.0)};
    const IkSolution ik = inverse_contact(kHand, 0, forward_contact(kHand, 0, beyond, link), link);
    CHECK(ik.status == IkStatus::joint_limit);
    CHECK(ik.joints.proximal_rad == Approx(beyond.proximal_rad).margin(1e-9));
    CHECK(ik.joints.distal_rad == Approx(beyond.distal_rad).margin(1e-9));
  }
  SECTION("a distal joint past its limit") {
    const FingerJoints beyond{deg_to_rad(-20.0), deg_to_rad(95.0)};
    const IkSolution ik = inverse_contact(kHand, 1, forward_contact(kHand, 1, beyond, link), link);
    CHECK(ik.status == IkStatus::joint_limit);
    CHECK(ik.joints.distal_rad == Approx(beyond.distal_rad).margin(1e-9));
  }
  SECTION("the limits themselves are reachable") {
    const FingerJoints edge{deg_to_rad(89.9), deg_to_rad(-30.0)};
    const IkSolution ik = inverse_contact(kHand, 0, forward_contact(kHand, 0, edge, link), link);
    CHECK(ik.status == IkStatus::ok);
  }
}

TEST_CASE("finger 2 is finger 1 mirrored about the middle of the bases", "[kinematics]") {
  const FingerJoints q{deg_to_rad(20.0), deg_to_rad(-35.0)};
  const VirtualLink link = link_at(30.0);
  const Vec2 p0 = forward_contact(kHand, 0, q, link), p1 = forward_contact(kHand, 1, q, link);
  CHECK(p0.x() + p1.x() == Approx(66.0));
  CHECK(p0.y() == Approx(p1.y()));
  // Positive angles bend both fingers inwards: towards +x for finger 1, -x for finger 2.
  const FingerJoints bent{deg_to_rad(10.0), 0.0};
  CHECK(forward_contact(kHand, 0, bent, link).x() > forward_contact(kHand, 0, {}, link).x());
  CHECK(forward_contact(kHand, 1, bent, link).x() < forward_contact(kHand, 1, {}, link).x());
}
