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
};

struct SimConfig {
  HandGeometry hand{};
  TactileCalibration calibration{};
  ModelTuning model{};
  TactileConfig tactile{};
  ServoConfig servo{};
  std::array<AxisLimits, kAxes> limits = sdh2_axis_limits();
  /// Power-on angles; axis 0 at 90° (fingers 0 and 2 opposed), fingers open.
  std::array<double, kAxes> start_rad{deg_to_rad(90.0), deg_to_rad(-15.0), deg_to_rad(25.0), 0.0, 0.0,
                                      deg_to_rad(-15.0), deg_to_rad(25.0)};
  double current_limit_a = 0.5;  ///< the library's moving current
  double encoder_resolution_rad = deg_to_rad(0.01);
  double encoder_noise_rad = deg_to_rad(0.005);
  /// The hand-over fixture lets go once each finger's normal force on the object (both its
  /// pads), averaged over release_average_s (first order), has stayed for release_average_s at
  /// or above the larger of release_force_n and weight_factor · m·g / (2·μ_true): a person
  /// handing an object over lets go of a grip they feel, not of a finger that knocks against it
  /// and bounces off, and of a heavy object only once the grip feels firm enough to carry it.
  /// Averaged, because against the held object a pad's contact comes and goes from one step to
  /// the next.
  double release_force_n = 0.3;
  double release_average_s = 0.05;
  /// m·g / (2·μ_true) is the normal force per finger at which friction on both sides carries
  /// the weight exactly. 1.0 lets go at that point and no later: the grip could hold the object,
  /// with no margin, so a controller that then loosens it lets it slide. 0 is the hand-over
  /// before the weight counted (a 0.3 N touch let go of objects up to 60 g; a 250 g one then
  /// dropped before the controller held it). For the shipped objects (20–30 g, μ 0.5–0.65)
  /// the weight's share is below release_force_n, so they are let go of as before.
  double weight_factor = 1.0;
  /// A person does not hold on forever: once both fingers have gripped at release_force_n for
  /// release_average_s (where the fixture let go before the weight counted), it lets go after
  /// release_patience_s anyway, as soon as both still grip at release_force_n. An object the
  /// hand grips too weakly for its weight then slides, and the controller has to cope. 1 s is
  /// several times what the core's closing takes from the first touch to F_d (0.1–0.3 s on the
  /// emulator), so a grip that was going to firm up has done so; infinity never gives up.
  double release_patience_s = 1.0;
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
  void set_velocities(const std::array<double, kAxes>& rad_s) { controller_.set_velocities(rad_s); }
  void set_accelerations(const std::array<double, kAxes>& rad_s2) { controller_.set_accelerations(rad_s2); }
  /// Returns the move's duration, as the firmware answers `m`.
  double start_move() { return controller_.start_move(); }
  void stop() { controller_.stop(); }
  /// Motor current limits per axis, 0–1 A (the firmware's `ilim`): they bound the joint torque.
  void set_current_limits(const std::array<double, kAxes>& amps) { current_limit_a_ = amps; }

  /// Advances by dt in whole physics steps (a remainder is carried to the next call).
  void step(double dt_s);

  JointReadings joint_readings();
  const TactileFrame& tactile_frame() const { return tactile_.frame(); }
  std::uint32_t tactile_frames() const { return tactile_.frames_published(); }
  const GroundTruth& truth() const { return truth_; }
  double time_s() const { return truth_.time_s; }
  const PoseController& controller() const { return controller_; }
  const std::string& mjcf() const { return mjcf_; }

 private:
  struct Handles;
  void physics_step();
  /// Drives the fingers of `d` towards the pose controller's reference; `frozen`: towards
  /// where the reference is now, at rest.
  void apply_servo(mjData_* d, bool frozen) const;
  void read_contacts();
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
  double hold_force_n_ = 0.0;  ///< the averaged force per finger at which the fixture lets go
  double gripped_s_ = 0.0;  ///< how long both averages have been at hold_force_n_ or above
  double touched_s_ = 0.0;  ///< how long both averages have been at release_force_n or above
  double patience_s_ = -1.0;  ///< time since both gripped at release_force_n; negative before
  std::array<double, 2> no_contact_s_{};
  std::array<double, 3> fixture_pose_{};
  std::vector<double> jac_a_, jac_b_;
};

}  // namespace sdh::sim
