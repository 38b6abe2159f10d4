// SPDX-License-Identifier: Apache-2.0
#pragma once
// Shared by the emulator's tests: the shipped scenarios and grasps placed by geometry.

#include "sdh/sdh_axes.hpp"
#include "sdh/sim/simulator.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace sdh::sim::test {

inline std::vector<std::string> shipped_scenarios() {
  return {"wood_block", "cardboard_box", "plastic_cylinder", "wood_cylinder", "plastic_ellipse", "wood_prism"};
}

inline Scenario shipped(const std::string& name) {
  return load_scenario(std::string(SDH_SIM_SCENARIO_DIR) + "/" + name + ".toml");
}

/// A shipped object centred at the height where the fingertips' flat parts, upright in
/// flat_pinch, face its sides. The scenario files place objects higher, where a closing hand's
/// pads meet them on their curved part; the tests of the pinch itself want the flat part.
inline Scenario for_flat_pinch(const std::string& name) {
  Scenario s = shipped(name);
  s.object.z_mm = 112.0;
  return s;
}

/// Targets for a pinch with both fingertips' flat parts vertical, pressed `squeeze_mm` into the
/// object's sides (each), axis 0 at 90°, thumb straight.
inline std::array<double, kAxes> flat_pinch(const HandGeometry& hand, const ObjectSpec& object, double squeeze_mm) {
  const ExtentX e = extent_x(object);
  const double pad_y = hand.tip_pad.flat_y_mm;
  const double left = object.x_mm + e.min_mm + squeeze_mm;                             // finger 0's pad plane
  const double right = hand.base_distance_mm - (object.x_mm + e.max_mm - squeeze_mm);  // finger 2's, mirrored
  const double p0 = std::asin((left - pad_y) / hand.proximal_link_mm);
  const double p1 = std::asin((right - pad_y) / hand.proximal_link_mm);
  return {deg_to_rad(90.0), p0, -p0, 0.0, 0.0, p1, -p1};
}

/// Runs the simulator for `duration_s` in 10 ms steps.
inline void run(Simulator& sim, double duration_s) {
  for (double t = 0.0; t < duration_s - 1e-9; t += 0.01) sim.step(0.01);
}

/// Where the core's kinematics put a contact `along_mm` along finger `finger`'s fingertip pad,
/// from the simulated encoders: what the daemon would compute.
inline Vec2 core_contact_point(const HandGeometry& hand, const JointReadings& r, int finger, double along_mm) {
  const auto& axes = kFingerAxes[finger];
  const FingerJoints q{r.angle_rad[axes[0]], r.angle_rad[axes[1]]};
  return forward_contact(hand, finger, q, virtual_link(pad_point(hand.tip_pad, along_mm).position_mm));
}

inline double grasp_force_n(const GroundTruth& t) {
  return 0.5 * (t.pads[1].normal_force_n + t.pads[3].normal_force_n);
}

}  // namespace sdh::sim::test

namespace sdh::sim::test {

/// A pinch of a cylinder of radius `radius_mm` centred on x = 33 mm, both fingertips' flat
/// parts tilted by `tilt_rad` (their distal links bent inwards), touching it at the middle of
/// their flat parts and pressed `squeeze_mm` in. The pad normals then point inwards and down at
/// `tilt_rad` below the horizontal, while the segment between the two contacts is horizontal:
/// the segment lies `tilt_rad` off each pad's normal.
struct TiltedPinch {
  std::array<double, kAxes> targets_rad;
  double object_z_mm;
};

inline TiltedPinch tilted_pinch(const HandGeometry& hand, double radius_mm, double tilt_rad, double squeeze_mm) {
  const FingertipPadShape& pad = hand.tip_pad;
  const double tx = pad.flat_start_x_mm + 0.5 * pad.flat_length_mm;
  const double c = std::cos(tilt_rad);
  const double s = std::sin(tilt_rad);
  const double centre_x = 0.5 * hand.base_distance_mm;
  // Centre = C + tx·u(γ) + (flat_y + R)·u(γ + π/2) with u(a) = (sin a, cos a), C = L1·u(θp).
  const double proximal =
      std::asin((centre_x - tx * s - (pad.flat_y_mm + radius_mm - squeeze_mm) * c) / hand.proximal_link_mm);
  const double untouched = std::asin((centre_x - tx * s - (pad.flat_y_mm + radius_mm) * c) / hand.proximal_link_mm);
  const double z = hand.proximal_link_mm * std::cos(untouched) + tx * c - (pad.flat_y_mm + radius_mm) * s;
  const double distal = tilt_rad - proximal;
  return {{deg_to_rad(90.0), proximal, distal, 0.0, 0.0, proximal, distal}, z};
}

}  // namespace sdh::sim::test

namespace sdh::sim::test {

/// A pinch of an object with vertical sides at x = 33 ∓ `half_width_mm`, both fingertips bent
/// inwards by `bend_rad` (θp + θd) so that the R60 arc touches the sides where its normal is
/// horizontal, arc angle = `bend_rad`; pressed `squeeze_mm` in. Returns the targets and the
/// contact height in `object_z_mm`.
inline TiltedPinch arc_pinch(const HandGeometry& hand, double half_width_mm, double bend_rad, double squeeze_mm) {
  const FingertipPadShape& pad = hand.tip_pad;
  const double tx = pad.arc_center_mm.x() + pad.arc_radius_mm * std::sin(bend_rad);
  const double ty = pad.arc_center_mm.y() + pad.arc_radius_mm * std::cos(bend_rad);
  const double c = std::cos(bend_rad);
  const double s = std::sin(bend_rad);
  // Σt point (tx, ty) lands at C + tx·u(γ) + ty·u(γ + π/2), u(a) = (sin a, cos a).
  const double side_x = 0.5 * hand.base_distance_mm - half_width_mm + squeeze_mm;
  const double proximal = std::asin((side_x - tx * s - ty * c) / hand.proximal_link_mm);
  const double z = hand.proximal_link_mm * std::cos(proximal) + tx * c - ty * s;
  const double distal = bend_rad - proximal;
  return {{deg_to_rad(90.0), proximal, distal, 0.0, 0.0, proximal, distal}, z};
}

}  // namespace sdh::sim::test
