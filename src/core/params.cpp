// SPDX-License-Identifier: Apache-2.0
#include "sdh/params.hpp"

#include <cmath>

namespace sdh {

namespace {
bool positive(double v) { return std::isfinite(v) && v > 0.0; }
bool pose_within_limits(const HandGeometry& hand, const FingerJoints& q) {
  return std::isfinite(q.proximal_rad) && std::isfinite(q.distal_rad) && within_joint_limits(hand, q);
}
bool layout_ok(const PadLayout& l) {
  return l.rows > 0 && l.cols > 0 && l.rows * l.cols <= kMaxPadTexels && positive(l.pitch_mm) && l.narrow_rows >= 0 &&
         l.narrow_rows <= l.rows && l.narrow_cols > 0 && l.narrow_cols <= l.cols;
}
}  // namespace

const char* first_config_error(const CoreConfig& config) {
  const HandGeometry& h = config.hand;
  const FingertipPadShape& pad = h.tip_pad;
  const ManipulationParams& p = config.params;
  const TactileCalibration& t = config.tactile;

  if (!positive(h.proximal_link_mm)) return "hand.proximal_link_mm must be > 0";
  if (!positive(h.base_distance_mm)) return "hand.base_distance_mm must be > 0";
  if (!(h.joint_min_rad < h.joint_max_rad)) return "hand.joint_min must be below hand.joint_max";
  if (!positive(pad.flat_length_mm) || !positive(pad.arc_length_mm) || !positive(pad.arc_radius_mm))
    return "hand.tip_pad lengths and radius must be > 0";
  // The arc must continue the flat part without a step: K sits one radius below the flat
  // part's end.
  if (std::abs(pad.flat_start_x_mm + pad.flat_length_mm - pad.arc_center_mm.x()) > 1e-6 ||
      std::abs(pad.arc_center_mm.y() + pad.arc_radius_mm - pad.flat_y_mm) > 1e-6)
    return "hand.tip_pad: the arc centre K must lie one radius below the end of the flat part";
  if (!layout_ok(h.distal_pad)) return "hand.distal_pad layout is inconsistent";
  if (!layout_ok(h.proximal_pad)) return "hand.proximal_pad layout is inconsistent";

  if (!positive(t.pressure_n_per_mm2_per_count)) return "tactile.pressure_n_per_mm2_per_count must be > 0";
  if (t.contact_threshold >= t.saturation_value)
    return "tactile.contact_threshold must be below tactile.saturation_value";
  if (t.saturation_value > kMaxTexelValue) return "tactile.saturation_value must be at most 4095";
  if (!(t.min_contact_force_n >= 0.0)) return "tactile.min_contact_force_n must be >= 0";

  if (!positive(p.desired_force_n)) return "params.desired_force_n must be > 0";
  if (!(p.force_band.min_n > 0.0 && p.force_band.min_n < p.desired_force_n))
    return "params.min_force_n must be > 0 and below params.desired_force_n";
  if (!(p.force_band.max_n > p.desired_force_n && std::isfinite(p.force_band.max_n)))
    return "params.max_force_n must be above params.desired_force_n";
  if (!positive(p.force_band.step_mm)) return "params.distance_step_mm must be > 0";
  if (!(positive(p.force_band.release_step_mm) && p.force_band.release_step_mm <= p.force_band.step_mm))
    return "params.release_step_mm must be > 0 and at most params.distance_step_mm";
  if (!positive(p.turn_step_rad) || p.turn_step_rad > deg_to_rad(5.0))
    return "params.turn_step_deg must be > 0 and at most 5 degrees";
  if (!positive(p.friction_coefficient)) return "params.friction_coefficient must be > 0";
  if (!(p.max_squeeze_mm >= p.force_band.step_mm && std::isfinite(p.max_squeeze_mm)))
    return "params.max_squeeze_mm must be at least params.distance_step_mm";
  if (!(p.lost_force_n >= 0.0 && p.lost_force_n < p.force_band.min_n))
    return "params.lost_force_n must be >= 0 and below params.min_force_n";
  if (!(p.lost_after_s >= 0.0 && std::isfinite(p.lost_after_s))) return "params.lost_after_s must be >= 0";
  if (!positive(p.max_input_age_s)) return "params.max_input_age_s must be > 0";
  if (!pose_within_limits(h, p.open_pose)) return "params.open_pose_deg is outside the joint limits";
  if (!pose_within_limits(h, p.closed_pose)) return "params.closed_pose_deg is outside the joint limits";
  if (!positive(p.close_speed_rad_s)) return "params.close_speed_deg_s must be > 0";
  if (!positive(p.close_lead_mm)) return "params.close_lead_mm must be > 0";
  if (!positive(p.close_timeout_s)) return "params.close_timeout_s must be > 0";
  if (!positive(p.pose_tolerance_rad)) return "params.pose_tolerance_deg must be > 0";
  if (!positive(p.settle_tolerance_rad)) return "params.settle_tolerance_deg must be > 0";
  if (!positive(p.settle_time_s)) return "params.settle_time_s must be > 0";
  if (!(p.move_timeout_s > p.settle_time_s && std::isfinite(p.move_timeout_s)))
    return "params.move_timeout_s must be above params.settle_time_s";
  if (!(p.regulation_interval_s >= 0.0 && std::isfinite(p.regulation_interval_s)))
    return "params.regulation_interval_s must be >= 0";
  const double half_pad_mm = 0.5 * pad.surface_length_mm();
  if (!(p.pad_tip_margin_mm >= 0.0 && p.pad_tip_margin_mm < half_pad_mm))
    return "params.pad_tip_margin_mm must be >= 0 and below half the pad's length";
  if (!(p.pad_joint_margin_mm >= 0.0 && p.pad_joint_margin_mm < half_pad_mm))
    return "params.pad_joint_margin_mm must be >= 0 and below half the pad's length";
  if (!positive(p.slip.creep_mm)) return "params.slip_creep_mm must be > 0";
  if (!(p.slip.force_drop_fraction > 0.0 && p.slip.force_drop_fraction < 1.0))
    return "params.slip_force_drop_fraction must be in (0, 1)";
  if (!positive(p.slip.rolling_mm)) return "params.slip_rolling_mm must be > 0";
  if (!(p.slip.smoothing > 0.0 && p.slip.smoothing <= 1.0)) return "params.slip_smoothing must be in (0, 1]";
  if (p.slip.reference_frames < 1 || p.slip.reference_frames > 30)
    return "params.slip_reference_frames must be in [1, 30]";
  if (!positive(p.slip.rest_joint_rad)) return "params.slip_rest_joint_deg must be > 0";
  if (!(p.slip_quiet_s >= 0.0 && std::isfinite(p.slip_quiet_s))) return "params.slip_quiet_s must be >= 0";
  if (!(p.grip_step_n >= 0.0 && std::isfinite(p.grip_step_n))) return "params.grip_step_n must be >= 0";
  if (!(p.max_grip_force_n >= p.force_band.max_n && std::isfinite(p.max_grip_force_n)))
    return "params.max_grip_force_n must be at least params.max_force_n";
  // The band keeps half its configured width below max_grip_force_n, the carry grip's with it.
  if (!(p.carry_force_n >= 0.0 &&
        p.carry_force_n <= p.max_grip_force_n - 0.5 * (p.force_band.max_n - p.force_band.min_n)))
    return "params.carry_force_n must be in [0, params.max_grip_force_n - (max_force_n - min_force_n) / 2]";
  if (!(p.uncertainty_per_turn >= 0.0 && std::isfinite(p.uncertainty_per_turn)))
    return "params.uncertainty_per_turn must be >= 0";
  if (!(p.uncertainty_per_turn_at_cone_edge >= 0.0 && std::isfinite(p.uncertainty_per_turn_at_cone_edge)))
    return "params.uncertainty_per_turn_at_cone_edge must be >= 0";
  if (!(p.uncertainty_per_friction_refusal >= 0.0 && std::isfinite(p.uncertainty_per_friction_refusal)))
    return "params.uncertainty_per_friction_refusal must be >= 0";
  if (!(p.uncertainty_per_slip_mm_rad >= 0.0 && std::isfinite(p.uncertainty_per_slip_mm_rad)))
    return "params.uncertainty_per_slip_mm_deg must be >= 0";
  if (!positive(p.trusted_uncertainty_rad)) return "params.trusted_uncertainty_deg must be > 0";
  return nullptr;
}

}  // namespace sdh
