// SPDX-License-Identifier: Apache-2.0
#pragma once
// The hand emulator in lockstep: two opposed SDH2 fingers and one object in MuJoCo, driven like
// the firmware's pose controller, read out as joint angles and DSACON32m frames, with the
// ground truth beside them.
//
//   Simulator sim(load_scenario(path), SimConfig{});
//   sim.set_targets(targets_rad); sim.start_move();
//   sim.step(0.01);  // physics at the model's timestep (1 kHz) inside
//   sim.joint_readings(); sim.tactile_frame(); sim.truth();
//
// Axes are the SDH2's seven; 1, 2 (finger 0) and 5, 6 (finger 2) are simulated, the others
// (base rotation, thumb) only follow their reference: the model is valid with axis 0 at 90°.

#include "sdh/geometry.hpp"
#include "sdh/sim/mjcf.hpp"
#include "sdh/sim/pose_controller.hpp"
#include "sdh/sim/scenario.hpp"
#include "sdh/sim/tactile_synth.hpp"
#include "sdh/sim/truth.hpp"
#include "sdh/tactile.hpp"

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <vector>

struct mjData_;  // MuJoCo's mjData

namespace sdh::sim {

/// The joint servo: a PD loop on the pose controller's reference, its torque limited by the
/// motor current limit. Index 0 proximal, 1 distal.
/// The stiffnesses put 2.2–2.9 N per mm of commanded penetration at the fingertip pads
/// (measured; in series, the proximal joint's 40 N·m/rad over a ~0.12 m lever and the distal
/// one's 5 N·m/rad over ~0.03 m yield about equally). The dampings give damping ratios of about
/// 0.8 (proximal) and 0.6 (distal) with the armature; the loops' natural frequencies, 17 and
/// 8 Hz, stay far below the 1 kHz physics rate.
struct ServoConfig {
  std::array<double, 2> stiffness_nm_per_rad{40.0, 5.0};
  std::array<double, 2> damping_nm_s_per_rad{0.6, 0.12};
  /// Torque at the full 1.0 A current: the SDH2 data sheet's 2.1 N·m proximal, 1.4 N·m distal.
  std::array<double, 2> torque_at_full_current_nm{2.1, 1.4};
  /// An axis powered off is held by its gearbox's friction up to this torque, as a real SDH2's
  /// fingers stay where they were when a program's close powers the axes off (the emulator's
  /// estimate: about twice what the links' own weight needs, a tenth of the motors' torque, so
  /// a squeezed object still pushes them open).
  std::array<double, 2> unpowered_holding_torque_nm{0.3, 0.1};
};

struct SimConfig {
  HandGeometry hand{};
  TactileCalibration calibration{};
  ModelTuning model{};
  TactileConfig tactile{};
  ServoConfig servo{};
  std::array<AxisLimits, kAxes> limits = sdh2_axis_limits();
  /// Power-on angles; axis 0 at 90° (fingers 0 and 2 opposed), fingers open.
  std::array<double, kAxes> start_rad{deg_to_rad(90.0),  deg_to_rad(-15.0), deg_to_rad(25.0), 0.0, 0.0,
                                      deg_to_rad(-15.0), deg_to_rad(25.0)};
  double current_limit_a = 0.5;  ///< the library's moving current
  double encoder_resolution_rad = deg_to_rad(0.01);
  double encoder_noise_rad = deg_to_rad(0.005);
  /// The hand-over fixture holds the object still until both fingers grip it: each finger's
  /// normal force on the object (both its pads), averaged over release_average_s (first order),
  /// has stayed at or above release_force_n for release_average_s. Averaged, because against
  /// the held object a pad's contact comes and goes from one step to the next: a person handing
  /// an object over lets go of a grip they feel, not of a finger that knocks against it and
  /// bounces off.
  double release_force_n = 0.3;
  double release_average_s = 0.05;
  /// What the person then does. false: lets go at once (the hand-over before the weight
  /// counted, kept for the v1 draw: a 0.3 N touch let go of objects up to 60 g, a 250 g one
  /// dropped). true: lets go when they feel the hand carry the object. Every trial_interval_s
  /// while the fingers grip, a copy of the state is stepped for trial_duration_s with the
  /// object free and the fingers' servo holding their references where they are now (at rest).
  /// In the trial's first half the object settles into the grip; the fixture lets go only if
  /// in its second half the object then moved less than trial_tolerance_mm and turned less
  /// than trial_tolerance_rad: the hand carries it. The trial sees what the contacts do (pads
  /// above the object's equator push it down, a taper squeezes it out), which a force
  /// threshold such as m·g / (2·μ) does not. It draws no random numbers and leaves the real
  /// state alone, so episodes stay what they were drawn to be. Nobody lets go while the fingers
  /// are still moving (any finger axis's reference in motion): the trial holds the references
  /// where they are, and closing fingers that go on pressing push a marginal grasp out.
  bool trial_release = true;
  /// As often as the grip's average settles (release_average_s): a grip that has firmed up is
  /// let go of within 0.05 s. While they run, the trials add up to twice the physics
  /// (duration / interval; a trial that sees a slide stops there), only during the hand-over.
  double trial_interval_s = 0.05;
  /// Two halves of 0.05 s. Settling: the fixture holds the object where the closing fingers
  /// met it, not where their forces balance, so a carried object shifts by 0.5–2 mm and turns
  /// by up to several degrees once free (measured on the wide draw), done within about 0.05 s.
  /// Resting: in the second half, an object that friction lets down at 0.5% of g (0.05 m/s²)
  /// already moves 0.2 mm.
  double trial_duration_s = 0.1;
  /// Over the trial's second half. Measured on the wide draw (about 700 trials, each judged by
  /// whether the object had come to rest after 0.4 s): the carried moved up to 0.1 mm and
  /// 0.3° (a few up to 0.5 mm, still settling: their next trial decides), the sliding more
  /// than 0.5 mm and 0.5°; two slow creeps pass either way.
  double trial_tolerance_mm = 0.2;
  double trial_tolerance_rad = deg_to_rad(0.5);
  /// A person does not hold on forever: once both fingers grip (as above), they let go after
  /// release_patience_s anyway, as soon as both still grip at release_force_n. An object the
  /// hand grips too weakly for its weight then slides, and the controller has to cope. 1 s is
  /// several times what the core's closing takes from the first touch to F_d (0.1–0.3 s on the
  /// emulator), so a grip that was going to firm up has done so; infinity never gives up, as
  /// the wide robustness draw's person does not: there a hand that never carries the object has
  /// failed to take it, which is counted, and not a fall.
  double release_patience_s = 1.0;
  /// A known weight resting on each fingertip pad (planar finger 0: SDH2 finger 0, 1: SDH2
  /// finger 2), as a lab lays the hand with a pad facing up and puts a mass on it to calibrate
  /// the pad (sdh-sim --pad-load). Its force reaches the pad's sensor spread evenly over
  /// pad_load_footprint_mm along the pad, centred on the texel row in the middle of the flat
  /// part (8.5 mm from the joint end), and across it as an object's (TactileConfig); and the
  /// truth (the pad's contact, normal force and place along it). Not the physics: the planar
  /// model has gravity in the fingers' plane, not onto a pad facing up, and the finger's servo
  /// holds its pose under the weight either way.
  std::array<double, 2> pad_load_n{};
  /// The weight's flat base along the pad: 8 mm spreads it over three texel rows, so that no
  /// texel saturates under a few hundred grams, and ends 0.85 mm inside the outer rows, so that
  /// little of what the elastomer spreads beyond them is lost under the contact threshold.
  double pad_load_footprint_mm = 8.0;
  /// Dropped: fallen this far below where it was released, or a finger without contact this long.
  double drop_distance_mm = 15.0;
  double drop_no_contact_s = 0.1;
  std::uint32_t seed = 1;
};

struct JointReadings {
  std::array<double, kAxes> angle_rad{};  ///< encoder-quantised, with noise
  std::array<double, kAxes> velocity_rad_s{};
  std::array<AxisState, kAxes> state{};
};

class Simulator {
 public:
  explicit Simulator(const Scenario& scenario, const SimConfig& config = {});
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  void set_targets(const std::array<double, kAxes>& targets_rad) { controller_.set_targets(targets_rad); }
  void set_profile(VelocityProfile profile) { controller_.set_profile(profile); }
  void set_mode(ControlMode mode) { controller_.set_mode(mode); }
  /// Velocity modes: each axis' signed velocity (PoseController::set_target_velocities).
  void set_target_velocities(const std::array<double, kAxes>& rad_s) { controller_.set_target_velocities(rad_s); }
  void set_velocities(const std::array<double, kAxes>& rad_s) { controller_.set_velocities(rad_s); }
  void set_accelerations(const std::array<double, kAxes>& rad_s2) { controller_.set_accelerations(rad_s2); }
  /// Returns the move's duration, as the firmware answers `m`.
  double start_move() { return controller_.start_move(); }
  void stop() { controller_.stop(); }
  /// The axis' reference moves to where the joint is, at rest (an axis powered on); an axis
  /// without a joint in the physics keeps its reference, which is where it is.
  void hold_where_it_is(int axis);
  /// The axis' reference stops where it is (an axis powered off).
  void halt(int axis) { controller_.hold_at(axis, controller_.reference_rad(axis)); }
  /// Motor current limits per axis, 0–1 A (the firmware's `ilim`): they bound the joint torque.
  void set_current_limits(const std::array<double, kAxes>& amps) { current_limit_a_ = amps; }
  /// Which axes are powered. One powered off applies no torque and is held only by its
  /// gearbox's friction (ServoConfig::unpowered_holding_torque_nm).
  void set_powered(const std::array<bool, kAxes>& powered);

  /// Advances by dt in whole physics steps (a remainder is carried to the next call).
  void step(double dt_s);

  JointReadings joint_readings();
  const TactileFrame& tactile_frame() const { return tactile_.frame(); }
  std::uint32_t tactile_frames() const { return tactile_.frames_published(); }
  const GroundTruth& truth() const { return truth_; }
  double time_s() const { return truth_.time_s; }
  const PoseController& controller() const { return controller_; }
  const std::string& mjcf() const { return mjcf_; }
  /// How many trial releases the hand-over has made (SimConfig::trial_release).
  int release_trials() const { return release_trials_; }

 private:
  struct Handles;
  void physics_step();
  /// Drives the fingers of `d` towards the pose controller's reference; `frozen`: towards
  /// where the reference is now, at rest (the trial release).
  void apply_servo(mjData_* d, bool frozen) const;
  /// The trial release: whether the hand carries the object if the fixture lets go now.
  bool trial_holds();
  /// Whether no finger axis's reference is moving: the hand has stopped closing or adjusting.
  bool fingers_still() const;
  void read_contacts();
  /// The pads' known weights (SimConfig::pad_load_n) on their sensors, and in the truth.
  void add_pad_loads_to_sensor();
  void add_pad_loads_to_truth();
  double pad_load_centre_mm() const;
  void update_drop(double dt_s);

  SimConfig config_;
  std::string mjcf_;
  std::unique_ptr<Handles> h_;
  PoseController controller_;
  TactileSynth tactile_;
  GroundTruth truth_;
  std::mt19937 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
  std::array<double, kAxes> current_limit_a_;
  double carry_s_ = 0.0;
  double release_z_mm_ = 0.0;
  std::array<double, 2> grip_force_n_{};  ///< each finger's averaged force on the held object
  double touched_s_ = 0.0;                ///< how long both averages have been at release_force_n or above
  double patience_s_ = -1.0;              ///< time since both gripped at release_force_n; negative before
  double since_trial_s_ = std::numeric_limits<double>::infinity();
  int release_trials_ = 0;
  std::array<double, 2> no_contact_s_{};
  std::array<double, 3> fixture_pose_{};
  std::vector<double> jac_a_, jac_b_;
};

}  // namespace sdh::sim
