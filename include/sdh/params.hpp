// SPDX-License-Identifier: Apache-2.0
#pragma once
// Every tunable of the manipulation method, with the paper's operating point as defaults.

#include "sdh/geometry.hpp"
#include "sdh/kinematics.hpp"
#include "sdh/slip.hpp"
#include "sdh/strategy.hpp"
#include "sdh/tactile.hpp"

namespace sdh {

struct ManipulationParams {
  /// F_d: closing ends (S_F) when the mean pad force exceeds it (paper: 2 N) and each pad feels
  /// more than F_min (this project's addition: a pinch on both sides).
  double desired_force_n = 2.0;
  /// F_min, F_max and λ of eq (17). The paper gives only λ = 1 mm; the band around F_d is
  /// this project's choice: wide enough that one λ step does not jump across it, and an F_max
  /// well above F_d because releasing is the direction that drops the object. Closing lands at
  /// 3–6 N as a rule (the tactile frames lag the touch), and releasing that to 3 N dropped heavy
  /// objects in the wide robustness draw (6 of 298 while turning, against 3 with 4.5 N).
  ForceBand force_band{1.5, 4.5, 1.0};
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
  /// A hand that reports when its move ends (Inputs::move_ends_in_s) ends a step sooner: once
  /// that time has passed, two readings since agree within `settle_tolerance_rad`, and two tactile
  /// frames taken since the first of them agree on the contacts; the settle window still ends one
  /// that does not.
  double settle_tolerance_rad = deg_to_rad(0.2);
  double settle_time_s = 0.15;
  double move_timeout_s = 3.0;
  /// Holding idle, the force is regulated at most this often, so each λ step is felt first.
  double regulation_interval_s = 0.25;

  /// A turn is refused (`pad_edge`) when a contact is, or would roll to, within these of its pad's
  /// ends, or within a texel of its side edges. At the tip end the object rolls off into nothing:
  /// on a round object the segment always passes through the centre, so the cone check alone
  /// never stops the contact rolling, and one that rolled to 4.5 mm of the pad's end fell; a
  /// contact on the very end is no contact to turn on (its force flickered between 0 and 15 N).
  /// At the joint end the proximal link is behind the pad, but the first row's centre is 1.7 mm
  /// from it and the barycenter cannot show a contact beyond: there the contact is no longer
  /// measured (the wood cylinder reached it at ±25°).
  double pad_tip_margin_mm = 5.0;
  double pad_joint_margin_mm = 2.0;
  /// Whether a turn near a pad's end is refused. Always on in use; off only for the robustness
  /// control experiment, like enforce_friction_check.
  bool enforce_pad_edge = true;

  /// What counts as a slip (see slip.hpp).
  SlipParams slip{};
  /// Whether a slip is acted on. Always on in use; off only for the robustness control experiment.
  bool enforce_slip_handling = true;
  /// After a slip, turns are refused (`slip`) until none has been seen for this long: in the
  /// sense of the step that slipped, or in both when it slipped at rest.
  double slip_quiet_s = 0.5;
  /// Each slip raises the force band by this, so the grip the object needs is learnt from the slips
  /// themselves: the pads measure no shear, and an object's weight is unknown. The band's F_max
  /// never rises above `max_grip_force_n`, and its F_min stays half the configured band's width
  /// below that.
  double grip_step_n = 0.5;
  double max_grip_force_n = 8.0;
  /// The grip an object is carried in: from the grasp on, the force is squeezed to at least this
  /// (as far as `max_squeeze_mm` lets the targets press) and released only above
  /// `max_grip_force_n`: the band is [carry_force_n, max_grip_force_n]. The pads measure no shear,
  /// so no weight is ever known, and a grip loosened towards what holds an object at rest drops
  /// it: on the emulator a heavy object does not creep first, it slides out within one quarter-λ
  /// loosening (a weighing that loosened the grip until the object crept dropped 37 of 1,962), and
  /// one held still at 4.4 N, needing some 3.7 N at rest, slid out in a turn step. 5.5 N carries
  /// 300 g at μ 0.4 with a margin of 1.5 (2·μ·F ≥ 1.5·m·g). At or below F_min there is no carry
  /// grip: the band is the configured one.
  double carry_force_n = 5.5;
  /// The estimate's uncertainty: a fraction of each executed step's turn, growing with how near
  /// the friction cone's edge the step was planned (the larger contact angle over α: 0 on the
  /// normal, 1 at the edge), a fraction of each step the friction check refused, and per
  /// millimetre a detected slip moved a contact. Fitted to the emulator's wide draw so that the
  /// error stays within the uncertainty + 0.25° after 97% of the presses (README, "Robustness on
  /// the emulator"; tools/robustness/fit-uncertainty). The estimate is not trusted beyond
  /// `trusted_uncertainty_rad`: 2° less the 0.25° the error may exceed the uncertainty by, so that
  /// a trusted estimate as honest as its uncertainty is less than 2° off.
  double uncertainty_per_turn = 0.01;
  double uncertainty_per_turn_at_cone_edge = 1.7;
  double uncertainty_per_friction_refusal = 0.1;
  double uncertainty_per_slip_mm_rad = deg_to_rad(1.0);
  double trusted_uncertainty_rad = deg_to_rad(1.75);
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
