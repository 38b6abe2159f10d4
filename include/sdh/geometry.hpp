// SPDX-License-Identifier: Apache-2.0
#pragma once
// Every dimension of the SDH2 that the manipulation core uses, in one place.
//
// Frames (see README "Conventions"):
// - The manipulation plane has coordinates (x, z) in millimetres. Σ_O sits at the base joint
//   of finger 1; x points towards finger 2's base, z points up, away from the palm.
// - Each finger is modelled in its own "finger frame": origin at its base joint, x pointing
//   inwards (towards the other finger), z up. Finger 1's finger frame is Σ_O; finger 2's is Σ_O
//   mirrored about x = base_distance/2. Both fingers therefore share one set of equations.
// - The fingertip frame Σt has its origin on the distal joint axis, x along the distal link
//   towards the tip, y perpendicular to it on the pad's side (towards the grasped object).

#include <Eigen/Core>

#include <numbers>

namespace sdh {

/// A point or direction in a plane: (x, z) in Σ_O or a finger frame, (x, y) in Σt. Millimetres.
using Vec2 = Eigen::Vector2d;

constexpr double deg_to_rad(double deg) { return deg * std::numbers::pi / 180.0; }
constexpr double rad_to_deg(double rad) { return rad * 180.0 / std::numbers::pi; }

/// Side profile of the fingertip pad in Σt (paper Fig. 4b): a flat part followed by an arc.
struct FingertipPadShape {
  double flat_start_x_mm = 17.5;  ///< where texel row 1 begins, measured along Σt's x axis
  double flat_y_mm = 15.0;        ///< height of the flat part above the distal link axis
  double flat_length_mm = 16.0;   ///< texel rows 1–5
  double arc_radius_mm = 60.0;
  Vec2 arc_center_mm{33.5, -45.0};  ///< K; the arc joins the flat part tangentially at x = 33.5
  double arc_length_mm = 28.2;      ///< texel rows 6–13

  double surface_length_mm() const { return flat_length_mm + arc_length_mm; }
};

/// Texel grid of one DSA 9205 matrix as the DSACON32m reports it: texel index = row·cols + col.
struct PadLayout {
  int rows = 13;             ///< along the finger
  int cols = 6;              ///< across the finger
  double pitch_mm = 3.4;     ///< texel size both ways: 44.2 mm / 13 rows, 20.4 mm / 6 columns
  bool row0_at_tip = false;  ///< true when row 0 is the row farthest from the joint
  int narrow_rows = 0;       ///< rows at the tip end where only the central `narrow_cols` exist
  int narrow_cols = 4;

  int texel_count() const { return rows * cols; }
  /// The columns [first, end) of `row` that exist on the physical pad (the distal pad is narrower
  /// near its tip); none for a row outside the grid.
  struct Columns {
    int first = 0;
    int end = 0;
  };
  Columns texel_columns(int row) const;
  /// Whether the texel exists on the physical pad.
  bool has_texel(int row, int col) const;
  /// Distance from the joint end of the sensing surface to the centre of a row, along the surface.
  double row_center_mm(int row) const;
  /// Offset of a column's centre from the pad's centre line, across the pad.
  double col_center_mm(int col) const { return (col + 0.5) * pitch_mm - 0.5 * cols * pitch_mm; }
};

constexpr int kDistalRows = 13;
constexpr int kProximalRows = 14;
constexpr int kPadCols = 6;
constexpr int kDistalTexels = kDistalRows * kPadCols;
constexpr int kProximalTexels = kProximalRows * kPadCols;
constexpr int kMaxPadTexels = kProximalTexels;

/// The two opposed fingers of the SDH2 in the manipulation plane.
struct HandGeometry {
  double proximal_link_mm = 86.5;  ///< base joint to distal joint
  double distal_link_mm = 68.5;    ///< distal joint to fingertip
  double base_distance_mm = 66.0;  ///< between the two base joints when axis 0 is at 90°
  FingertipPadShape tip_pad{};
  /// Row 0 is at the tip end on both pads; the distal pad's five tip rows are 4 texels wide
  /// (the controller's static mask on real SDH2s: columns 0 and 5 of rows 0–4 do not exist).
  PadLayout distal_pad{kDistalRows, kPadCols, 3.4, true, 5, 4};
  PadLayout proximal_pad{kProximalRows, kPadCols, 3.4, true, 0, 4};
  double joint_min_rad = deg_to_rad(-90.0);  ///< firmware limits of axes 1, 2, 5 and 6
  double joint_max_rad = deg_to_rad(90.0);
};

}  // namespace sdh
