// SPDX-License-Identifier: Apache-2.0
#include "quasi_static_plant.hpp"

#include "sdh/friction.hpp"
#include "sdh/strategy.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sdh::test {

QuasiStaticPlant::QuasiStaticPlant(const HandGeometry& hand, const SlabObject& object, const OpposedJoints& joints)
    : hand_(hand), object_(object), joints_(joints) {
  place_contacts(joints);
}

double QuasiStaticPlant::tangent_along_mm(int i, const FingerJoints& q) const {
  // In the finger frame the pad normal at arc angle a points inwards, (θ − a) below the
  // horizontal, θ being the fingertip's tilt; the face's inward normal is its tilt below it.
  const double arc_angle = q.proximal_rad + q.distal_rad - object_.face_tilt_rad[i];
  const FingertipPadShape& pad = hand_.tip_pad;
  const double half_texel = 0.5 * hand_.distal_pad.pitch_mm;
  return std::clamp(pad.flat_length_mm + pad.arc_radius_mm * arc_angle, half_texel,
                    pad.surface_length_mm() - half_texel);
}

void QuasiStaticPlant::place_contacts(const OpposedJoints& q) {
  for (int i = 0; i < kFingers; ++i) {
    along_mm_[i] = tangent_along_mm(i, q[i]);
    pad_[i] = pad_point(hand_.tip_pad, along_mm_[i]);
    link_[i] = virtual_link(pad_[i].position_mm);
  }
}

void QuasiStaticPlant::command(const OpposedJoints& targets) {
  joints_ = targets;
  force_n_ = 0.0;
  if (dropped_) return;
  if (!held_) place_contacts(targets);  // still free: the pads meet the faces where they are tangent
  const Vec2 p0 = forward_contact(hand_, 0, targets[0], link_[0]);
  const Vec2 p1 = forward_contact(hand_, 1, targets[1], link_[1]);

  if (!held_) {
    double left = p0.x() - (object_.center_x_mm - object_.width_mm / 2);   // finger 0 into the slab
    double right = (object_.center_x_mm + object_.width_mm / 2) - p1.x();  // finger 1 into the slab
    // A lone finger pushes the free slab along until the other one meets it.
    if (left > 0.0 && right <= 0.0) {
      const double shift = std::min(left, -right);
      object_.center_x_mm += shift, left -= shift, right += shift;
    } else if (right > 0.0 && left <= 0.0) {
      const double shift = std::min(right, -left);
      object_.center_x_mm -= shift, right -= shift, left += shift;
    }
    if (!(left > 0.0 && right > 0.0)) return;
    held_ = true;
    // The faces hold the contacts apart at the width across and whatever their heights differ by.
    grip_distance_mm_ = std::hypot(object_.width_mm, p1.y() - p0.y());
  }

  const double commanded_distance = (p1 - p0).norm();
  if (commanded_distance >= grip_distance_mm_) {  // the pads let go: it falls
    held_ = false;
    dropped_ = true;
    return;
  }
  force_n_ = object_.stiffness_n_per_mm * (grip_distance_mm_ - commanded_distance);
  // The rigid object holds the pads apart at its width, centred where they were commanded.
  const Vec2 mid = (p0 + p1) / 2;
  const Vec2 half = (p1 - p0).normalized() * (grip_distance_mm_ / 2);
  const std::array<Vec2, kFingers> reached{mid - half, mid + half};
  for (int i = 0; i < kFingers; ++i) {
    const IkSolution ik = inverse_contact(hand_, i, reached[i], link_[i]);
    if (ik.status != IkStatus::out_of_reach) joints_[i] = ik.joints;
  }
  if (!gripped_) grip_angle_rad_ = segment_angle(reached[0], reached[1]), gripped_ = true;
  orientation_rad_ = std::remainder(segment_angle(reached[0], reached[1]) - grip_angle_rad_, 2 * std::numbers::pi);

  std::array<Vec2, kFingers> normal;
  for (int i = 0; i < kFingers; ++i) {
    normal[i] = tip_direction_to_world(forward_pose(hand_, i, joints_[i]), pad_[i].normal);
  }
  if (!check_friction(reached, normal, object_.friction_coefficient).holds) {
    held_ = false;
    dropped_ = true;
    force_n_ = 0.0;
  }
}

std::array<Contact, kFingers> QuasiStaticPlant::contacts() const {
  std::array<Contact, kFingers> out{};
  if (!held_ || force_n_ <= 0.0) return out;
  for (int i = 0; i < kFingers; ++i) {
    out[i] = Contact{.present = true, .force_n = force_n_, .along_mm = along_mm_[i], .texels = 4};
  }
  return out;
}

}  // namespace sdh::test
