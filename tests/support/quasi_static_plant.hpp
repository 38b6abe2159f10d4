// SPDX-License-Identifier: Apache-2.0
#pragma once
// A quasi-static stand-in for two fingers and a rigid slab, for testing the core's sequencing.
//
// It is deliberately simple, and it is not the emulator (vcan-sim/ has the physics):
// - the fingers reach their targets at once unless the object stops them;
// - before the grasp the object is a slab of `width_mm` with vertical faces, pushed along by a
//   lone finger; once both pads press on it, it is carried rigidly by the two contact points;
// - each pad touches where its surface is tangent to the face it meets (faces may be tilted);
//   from the grasp on, contacts stay at those places on the pads (no rolling), so the
//   orientation estimate is exact here;
// - both pads press with stiffness · (width − commanded contact distance);
// - it falls when the pads let go, or when the segment between the contacts leaves the true
//   friction cone at either pad.

#include "sdh/kinematics.hpp"
#include "sdh/tactile.hpp"

#include <array>

namespace sdh::test {

struct SlabObject {
  double width_mm = 30.0;
  double center_x_mm = 33.0;
  double friction_coefficient = 0.6;  ///< μ_true
  double stiffness_n_per_mm = 2.5;    ///< of the servo pressing into the object (the emulator: 2.2–2.9)
  /// Tilt of the face each finger meets, from vertical, positive with its top leaning towards
  /// that finger. Non-zero tilts put the contacts at unknown, uneven places on the pads.
  std::array<double, kFingers> face_tilt_rad{0.0, 0.0};
};

class QuasiStaticPlant {
 public:
  QuasiStaticPlant(const HandGeometry& hand, const SlabObject& object, const OpposedJoints& joints);

  void command(const OpposedJoints& targets);

  const OpposedJoints& joints() const { return joints_; }
  std::array<Contact, kFingers> contacts() const;
  bool held() const { return held_; }
  bool dropped() const { return dropped_; }
  /// The object's true rotation since it was first gripped, counter-clockwise positive.
  double orientation_rad() const { return orientation_rad_; }

 private:
  /// Where finger `i`'s pad is tangent to its face when the fingertip is at `q`.
  double tangent_along_mm(int i, const FingerJoints& q) const;
  void place_contacts(const OpposedJoints& q);

  HandGeometry hand_;
  SlabObject object_;
  std::array<double, kFingers> along_mm_{};
  std::array<VirtualLink, kFingers> link_{};
  std::array<PadPoint, kFingers> pad_{};
  OpposedJoints joints_;
  bool held_ = false;
  bool dropped_ = false;
  bool gripped_ = false;
  double force_n_ = 0.0;
  double grip_distance_mm_ = 0.0;  ///< between the contacts, fixed by the rigid object
  double grip_angle_rad_ = 0.0;
  double orientation_rad_ = 0.0;
};

}  // namespace sdh::test
