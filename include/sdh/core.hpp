// SPDX-License-Identifier: Apache-2.0
#pragma once
// The manipulation core: one step() per control tick, from the latest readings and the pending
// operator command to joint targets. Pure: no I/O, no clock (time comes in with the inputs),
// no allocation, no exceptions. The same inputs always give the same outputs.

#include "sdh/codes.hpp"
#include "sdh/friction.hpp"
#include "sdh/kinematics.hpp"
#include "sdh/orientation.hpp"
#include "sdh/params.hpp"
#include "sdh/slip.hpp"
#include "sdh/tactile.hpp"

#include <array>
#include <limits>
#include <optional>

namespace sdh {

struct Inputs {
  double time_s = 0.0;                       ///< monotonic time of this step; any origin
  OpposedJoints joints{};                    ///< measured joint angles, planar model (see sdh_axes.hpp)
  double joints_age_s = 0.0;                 ///< how old `joints` is at time_s
  std::array<Contact, kFingers> contacts{};  ///< fingertip pads of finger 0 and finger 1
  double tactile_age_s = 0.0;                ///< how old `contacts` is at time_s
  Command command = Command::none;
  /// The latest targets have not reached the hand yet: a slow link, or a hand still carrying out
  /// its last move, makes them wait (on the SDH2 until `p` and then `m` are answered). Until
  /// they have, fingers standing still do not mean a move has ended, and no tactile frame shows
  /// their effect. Callers that cannot tell leave it false.
  bool targets_pending = false;
  /// When the hand's move to the latest targets ends, from time_s, by the duration its controller
  /// reported (the SDH2 answers `m` with it): positive while it runs, negative once it has ended.
  /// Meaningful only while targets_pending is false. With it a turn step ends once the move has
  /// ended, the fingers were seen still and two tactile frames since agree, instead of after the
  /// settle window; callers that cannot tell leave it NaN, and the settle window alone ends a move.
  double move_ends_in_s = std::numeric_limits<double>::quiet_NaN();
};

struct Outputs {
  State state = State::init;
  OpposedJoints targets{};          ///< joint targets to hold or move to
  bool targets_changed = false;     ///< true when `targets` differ from the previous step's
  Command command = Command::none;  ///< the command this step received
  Refusal refusal = Refusal::none;  ///< why this step's command or computed turn was not done
  Event event = Event::none;

  bool inputs_fresh = false;   ///< readings were recent and finite
  bool both_contacts = false;  ///< both fingertip pads feel contact (and inputs are fresh)
  std::array<Vec2, kFingers> contact_points_mm{Vec2::Zero(), Vec2::Zero()};  ///< P1, P2 in Σ_O
  double grasp_force_n = 0.0;                                                ///< F_k (eq 15)
  double contact_distance_mm = 0.0;                                          ///< d_k (eq 18)
  bool force_signal = false;                                                 ///< S_F: F_k > F_d
  FrictionCheck current_friction{};                                          ///< of the measured configuration
  /// S_G of the turn computed this step; empty when none got that far (no turn asked for, or
  /// refused before: stale readings, no contact, out of reach).
  std::optional<FrictionCheck> planned_friction;

  bool grasp_established = false;    ///< an orientation reference exists
  double orientation_rad = 0.0;      ///< φ: last estimate since the grasp, cw negative
  double contact_segment_rad = 0.0;  ///< the paper's φ: the contact segment's turn since the grasp
  double squeeze_mm = 0.0;           ///< how far the targets sit inside the object
  /// Each pad's contact along its surface from the joint end (c_x), as measured; 0 without one.
  std::array<double, kFingers> contact_along_mm{};

  /// A slip seen this step (event `slip`, unless a weightier event took the step), with evidence.
  SlipReport slip{};
  /// How far the force band has risen for this grasp: each slip raises it by grip_step_n.
  double grip_raise_n = 0.0;
  /// The force band the grip is held in now, [F_min, F_max]: the carry grip's, raised by slips.
  std::array<double, 2> force_band_n{};
  /// How far φ may be off the object's true turn (see ManipulationParams), and whether that is
  /// still within trusted_uncertainty_rad. Meaningless without a grasp.
  double orientation_uncertainty_rad = 0.0;
  bool orientation_trusted = true;
};

class Core {
 public:
  /// `config` must pass first_config_error(); the core does not check it again.
  explicit Core(const CoreConfig& config);

  Outputs step(const Inputs& in);

  /// After a restart of the daemon, the hand's firmware may still hold an object with the
  /// targets it was last sent. Before the first command, when both pads feel at least
  /// lost_force_n, this takes `held_targets` as the core's own and enters S_grasp with a fresh
  /// orientation reference, as if the grasp had just been made; otherwise it changes nothing.
  /// Returns whether it resumed. Call it before step() on the first fresh readings.
  bool resume_grasp(const Inputs& in, const OpposedJoints& held_targets);

  State state() const { return state_; }
  const CoreConfig& config() const { return config_; }

 private:
  struct Measurement;

  Measurement measure(const Inputs& in) const;
  // True when the command changed the state; the step then ends with the new state's entry.
  bool handle_command(const Inputs& in, Outputs& out);
  void run_close(const Inputs& in, const Measurement& m, Outputs& out);
  void run_open(const Inputs& in, Outputs& out);
  void run_grasp(const Inputs& in, const Measurement& m, Outputs& out);
  /// Moves the contacts by λ when the force is out of band and the last adjustment is old enough
  /// (or at once); returns whether it did.
  bool regulate_force(const Inputs& in, const Measurement& m, Outputs& out, bool at_once = false);
  void run_turn(const Inputs& in, const Measurement& m, double turn_rad, Outputs& out);
  void run_move(const Inputs& in, const Measurement& m, Outputs& out);

  /// The force band before any slip: the configured one, or the carry grip's.
  ForceBand unraised_band() const;
  /// The force band of this grasp: the unraised one raised by the slips seen.
  ForceBand band() const;
  /// Feeds a new tactile frame to the slip detector; returns what it saw.
  SlipReport watch_for_slip(const Inputs& in, const Measurement& m);
  /// Acts on a slip: the band rises, the grip squeezes at once, turns wait (in `sense`, or both
  /// when 0), and the estimate's uncertainty grows.
  void react_to_slip(const Inputs& in, const SlipReport& slip, double sense, Outputs& out);
  /// How far a contact at `along_mm` is inside the pad's end margins; negative within one.
  double pad_edge_room_mm(double along_mm) const;
  /// Whether a contact is within a texel of its pad's side edge.
  bool near_side_edge(double along_mm, double across_mm) const;

  void enter(State next, const Inputs& in);
  void enter_open(const Inputs& in, Outputs& out);
  void enter_grasp(const Inputs& in, const Measurement& m);
  bool object_lost(const Inputs& in, const Measurement& m);
  void lose_object(const Inputs& in, Outputs& out);
  bool settled(const Inputs& in);
  /// Whether the move is over by the hand's own account (see Inputs::move_ends_in_s): ended, two
  /// joint readings since then that agree, and two tactile frames taken since the first of them
  /// whose contacts agree.
  bool move_ended(const Inputs& in);
  void await_targets(const Inputs& in);
  void set_targets(const OpposedJoints& targets, Outputs& out);
  /// The one place targets_ changes, so that target_poses_ always goes with it.
  void assign_targets(const OpposedJoints& targets);

  CoreConfig config_;
  State state_ = State::init;
  OpposedJoints targets_{};
  OpposedPoses target_poses_;  ///< forward_poses(targets_): the commanded contacts are taken from them
  bool have_targets_ = false;
  double last_time_s_ = 0.0;
  bool have_time_ = false;
  double state_entered_s_ = 0.0;

  OrientationEstimator orientation_;
  bool grasp_established_ = false;
  double orientation_rad_ = 0.0;
  double contact_segment_rad_ = 0.0;
  double squeeze_mm_ = 0.0;
  /// How far each contact rolled along its pad in the last turn step, per counter-clockwise step.
  std::array<double, kFingers> rolling_mm_per_step_{};
  std::array<double, kFingers> along_at_turn_mm_{};  ///< where the contacts were when it began
  double turn_sense_ = 1.0;                          ///< +1 counter-clockwise, −1 clockwise
  double last_regulation_s_ = 0.0;
  /// A tactile frame shows the grasp as it is only when taken at or after this: the end of the
  /// last move, or the last force adjustment plus settle_time_s.
  double tactile_current_from_s_ = 0.0;
  double lost_since_s_ = 0.0;
  bool lost_suspected_ = false;

  OpposedJoints settle_reference_{};
  double settle_since_s_ = 0.0;
  /// move_ended(): the first joint reading taken after the move ended (or after the fingers last
  /// moved beyond settle_tolerance_rad since), and when it was taken.
  OpposedJoints still_reference_{};
  double still_since_s_ = 0.0;
  bool have_still_reference_ = false;
  /// The first tactile frame taken since then: when, and where its contacts were along the pads.
  double still_frame_s_ = 0.0;
  std::array<double, kFingers> still_along_mm_{};
  bool have_still_frame_ = false;

  SlipDetector slip_detector_;
  double last_frame_s_ = -1e300;  ///< when the last tactile frame the detector saw was taken
  OpposedJoints slip_joints_{};   ///< the joints the contacts are watched at; moved, they start afresh
  bool have_rolling_ = false;     ///< rolling_mm_per_step_ was measured on a step of this grasp
  double grip_raise_n_ = 0.0;
  bool squeeze_now_ = false;  ///< a slip asks for the force regulation without waiting
  double slip_quiet_until_s_ = -1e300;
  double slip_sense_ = 0.0;         ///< the sense turns are refused in after a slip; 0 both
  bool loosened_for_turn_ = false;  ///< the pending turn loosened the grip; it waits for the watch
  bool step_squeezed_ = false;      ///< the step being made squeezed too
  double uncertainty_rad_ = 0.0;
};

}  // namespace sdh
