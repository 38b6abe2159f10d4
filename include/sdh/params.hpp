#pragma once
// Every tunable of the manipulation method, with the paper's operating point as defaults.

#include "sdh/geometry.hpp"
#include "sdh/kinematics.hpp"
#include "sdh/strategy.hpp"
#include "sdh/tactile.hpp"

namespace sdh {

struct ManipulationParams {
  /// F_d: closing ends (S_F) when the mean pad force exceeds it (paper: 2 N) and each pad feels
  /// more than F_min (this project's addition: a pinch on both sides).
  double desired_force_n = 2.0;
  /// F_min, F_max and λ of eq (17). The paper gives only λ = 1 mm; the band around F_d is
  /// this project's choice: wide enough that one λ step does not jump across it.
  ForceBand force_band{1.5, 3.0, 1.0};
  /// Δφ per manipulation step. Paper: 0.25°.
  double turn_step_rad = deg_to_rad(0.25);
  /// μ used by the friction check: the paper's worst case for rubber on wood, cardboard, plastic.
  double friction_coefficient = 0.4;
  /// Whether a turn step that fails S_G is refused. Always on in use (the daemon's configuration
  /// does not offer it); it exists for the robustness figures' control experiment, which turns
  /// it off to show that the same sessions then drop objects.
  bool enforce_friction_check = true;
  /// Limit on how far the joint targets may sit inside the object along the contact segment.
  /// Position-controlled fingers press by being commanded into the object; this bounds it.
  double max_squeeze_mm = 6.0;

  /// The object is lost when, for `lost_after_s`, a pad loses contact or the grasp force falls
  /// below `lost_force_n`.
  double lost_force_n = 0.3;
  double lost_after_s = 0.3;
  /// Joint or tactile readings older than this are not acted on.
  double max_input_age_s = 0.25;

  /// Closing moves each finger's targets from where it is towards `closed_pose` (joint space,
  /// the fastest joint at `close_speed_rad_s`) until its pad feels F_d. Reaching the closed pose
  /// with nothing between the pads means "nothing grasped"; so does `close_timeout_s`.
  FingerJoints open_pose{deg_to_rad(-15.0), deg_to_rad(25.0)};
  FingerJoints closed_pose{deg_to_rad(12.0), deg_to_rad(-2.0)};
  double close_speed_rad_s = deg_to_rad(20.0);
  /// While closing, the targets put the middle of each fingertip pad at most this far ahead of
  /// where it is. The emulated servo presses 2–3 N per mm at the pads: the lead must leave room
  /// above F_d (or the fingers only creep towards a grasp) and stay near F_max (or a finger
  /// squeezes the object out while a late tactile frame has not yet told it to stop).
  double close_lead_mm = 1.5;
  double close_timeout_s = 20.0;

  /// A finger is at a pose when both measured joints are within this of it.
  double pose_tolerance_rad = deg_to_rad(1.0);
  /// A motion has settled when no joint has moved more than `settle_tolerance_rad` for
  /// `settle_time_s`. Pressing fingers never reach their targets, so settling ends a step.
  double settle_tolerance_rad = deg_to_rad(0.2);
  double settle_time_s = 0.15;
  double move_timeout_s = 3.0;
  /// Holding idle, the force is regulated at most this often, so each λ step is felt first.
  double regulation_interval_s = 0.25;
};

struct CoreConfig {
  HandGeometry hand{};
  TactileCalibration tactile{};
  ManipulationParams params{};
};

/// The first inconsistency in `config` as a message naming the field, or nullptr when it is
/// usable. Not for the real-time path (it is cheap, but it is meant for start-up).
const char* first_config_error(const CoreConfig& config);

}  // namespace sdh
