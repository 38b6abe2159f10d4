// SPDX-License-Identifier: Apache-2.0
#pragma once
// Forward and inverse kinematics of the two opposed fingers, contact point included.
//
// One convention throughout, the SDH2 firmware's: a joint at 0 points its link straight up, and
// (in the planar model) a positive angle bends the link inwards, towards the other finger. With
// ψ = π/2 − φ the angle between the distal link and the virtual link, a contact point in the
// finger frame is
//
//   P = L1·u(θp) + r·u(θp + θd + ψ),    u(a) = (sin a, cos a).
//
// The paper's eqs (5)–(8) are this with θ measured from the horizontal (θ_paper = π/2 − θ, for
// both joints); its IK (9)–(13) uses yet another reference, which is why the two do not invert
// each other as printed. The inverse here solves the triangle (base, distal joint, P) by the
// cosine law. Of its two elbows only the one with e = θd + ψ > 0, the virtual link bending
// inwards towards the object, keeps the fingers opposed (the paper's opposed-fingers branch);
// the other is never returned.
// How SDH2 axes map onto this model is in sdh/sdh_axes.hpp.

#include "sdh/contact_geometry.hpp"
#include "sdh/geometry.hpp"

#include <array>
#include <cmath>
#include <cstdint>

namespace sdh {

/// Finger 0 is the paper's finger 1 (SDH2 finger 0, axes 1 and 2, at x = 0); finger 1 is the
/// paper's finger 2 (SDH2 finger 2, axes 5 and 6, at x = base distance).
constexpr int kFingers = 2;

struct FingerJoints {
  double proximal_rad = 0.0;
  double distal_rad = 0.0;
};

using OpposedJoints = std::array<FingerJoints, kFingers>;

/// Unit vector at angle `a` from the z axis, positive towards +x: u(a) = (sin a, cos a).
inline Vec2 link_direction(double a) { return {std::sin(a), std::cos(a)}; }

/// Converts between a finger frame and Σ_O. Finger 0's frame is Σ_O; finger 1's is mirrored.
Vec2 finger_to_world_point(const HandGeometry& hand, int finger, const Vec2& p);
Vec2 finger_to_world_direction(int finger, const Vec2& d);
Vec2 world_to_finger_point(const HandGeometry& hand, int finger, const Vec2& p);

/// Where a finger's links and pad are, in Σ_O.
struct FingerPose {
  Vec2 distal_joint_mm;  ///< C
  Vec2 tip_x_axis;       ///< Σt's x axis (along the distal link)
  Vec2 tip_y_axis;       ///< Σt's y axis (towards the pad side)
};

FingerPose forward_pose(const HandGeometry& hand, int finger, const FingerJoints& q);

/// Both fingers' poses. The core computes them once a step for the measured joints and once for
/// each change of its targets, and hands them on: the trigonometry was recomputed for the same
/// joints up to six times a step, two fifths of a turn step's time.
using OpposedPoses = std::array<FingerPose, kFingers>;
OpposedPoses forward_poses(const HandGeometry& hand, const OpposedJoints& q);

/// A point given in Σt of a finger, mapped to Σ_O.
Vec2 tip_point_to_world(const FingerPose& pose, const Vec2& tip_point_mm);
Vec2 tip_direction_to_world(const FingerPose& pose, const Vec2& tip_direction);

/// The contact point in Σ_O for joints `q` and the contact's virtual link.
Vec2 forward_contact(const HandGeometry& hand, int finger, const FingerJoints& q, const VirtualLink& link);

enum class IkStatus : std::uint8_t {
  ok = 0,
  out_of_reach = 1,  ///< no joint angles put that pad point there (too far or too close)
  joint_limit = 2,   ///< the opposed solution needs an angle outside the joint limits
};

struct IkSolution {
  IkStatus status = IkStatus::out_of_reach;
  FingerJoints joints{};  ///< the opposed solution; only meaningful when status is ok or joint_limit
};

/// Joint angles that put the pad point at the end of `link` onto `target_mm` (Σ_O). Targets
/// that cannot be reached within the limits are reported as such; nothing is clamped.
IkSolution inverse_contact(const HandGeometry& hand, int finger, const Vec2& target_mm, const VirtualLink& link);

bool within_joint_limits(const HandGeometry& hand, const FingerJoints& q);

}  // namespace sdh
