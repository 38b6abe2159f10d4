// SPDX-License-Identifier: Apache-2.0
#pragma once
// One robustness episode on the lockstep rig: the object is handed over, grasped, and turned by
// the plan's presses, each once the previous one has finished; the emulator's ground truth,
// which the daemon never sees, judges it.

#include "episode_plan.hpp"

#include "sdh/codes.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace sdh::robustness {

/// How an episode ended.
enum class Ending {
  completed,    ///< every press made, the object still held
  fell,         ///< the object left the fingers (the emulator's drop detection)
  not_grasped,  ///< closing ended without a grasp (nothing grasped, or timed out)
  /// The object fell while the fingers closed, before any grasp or turn: a touch that was not yet
  /// a pinch ended the hand-over. Not a fall of the turning controller, so counted apart.
  dropped_closing,
  stuck,  ///< a press was not finished within 10 simulated seconds
  /// Grasped, but when the hand-over let go (the wide draw's operator waits for that before
  /// the first press) the object fell: the grasp could not carry its weight.
  fell_at_release,
  /// Grasped, but the hand-over never let go: the person felt the hand not carry the object and
  /// kept it (the wide draw's person waits kCarryWaitS). The hand failed to take it; not a fall.
  not_carried,
};

/// How long the wide draw's operator waits, from the grasp, for the hand-over to let go.
constexpr double kCarryWaitS = 3.0;
const char* to_string(Ending ending);

/// One press while grasped, judged by the emulator's truth: what the estimate φ said the object
/// turned by over the press and what it really turned by. They differ when the object slipped
/// on the pads (the estimate assumes it does not).
struct PressRecord {
  int index = 0;               ///< in the plan's presses, from 0
  double estimated_deg = 0.0;  ///< φ after the press − φ before
  double true_deg = 0.0;       ///< the true rotation over the press
  /// Bit e set: the core emitted Event e during the press (from its request to its end); the
  /// bit of Event::slip also when a weightier event took the tick of a slip it saw.
  std::uint32_t events = 0;
  /// Bit k set: the core saw a slip of SlipKind k during the press.
  std::uint32_t slip_kinds = 0;
  /// How far the object slid on the distal pad that slid more, by the truth, over the press.
  double true_slip_mm = 0.0;
  /// After the press: |φ − the true rotation since the grasp|, and what the core said of φ.
  double error_deg = 0.0;
  double uncertainty_deg = 0.0;
  bool trusted = true;
  /// Of the turn executed in the press: the larger contact's angle to its normal over the cone's
  /// half-angle (S_G holds below 1); 0 when none was executed.
  double cone_use = 0.0;
  /// The inputs of the core's uncertainty, so that its model can be fitted offline: the turn it
  /// executed in the press (|Δφ| commanded; 0 when refused), why it refused one (Refusal::none
  /// when it did not), and the distance the slips it saw moved a contact, since the last judged
  /// press (the first press's from the grasp on, as the core counts them).
  double turn_deg = 0.0;
  Refusal refusal = Refusal::none;
  double slip_seen_mm = 0.0;

  bool saw(Event e) const { return (events >> static_cast<unsigned>(e) & 1u) != 0; }
  bool saw(SlipKind k) const { return (slip_kinds >> static_cast<unsigned>(k) & 1u) != 0; }
  double slip_deg() const;
};

/// The pads' share over the first 0.1 s of the grasp, by the truth (each pad's largest normal
/// force, and where along the distal pads it was): which pads the object met.
struct GraspContact {
  std::array<double, 2> distal_n{};  ///< fingers 0 and 2
  std::array<double, 2> proximal_n{};
  std::array<double, 2> distal_along_mm{};  ///< along the fingertip pad: 0–16 flat, then the arc
};

struct EpisodeResult {
  Ending ending = Ending::completed;
  int presses_made = 0;
  int turns_executed = 0;
  std::array<int, 16> refusals{};  ///< turn_refused events, by Refusal code
  /// |φ − true rotation since the grasp| after each press while grasped, degrees.
  std::vector<double> error_deg;
  double min_rotation_deg = 0.0;  ///< true rotation since the grasp: most clockwise reached
  double max_rotation_deg = 0.0;  ///< most counter-clockwise reached
  double simulated_s = 0.0;
  /// The core's last event: why closing ended without a grasp, or what it saw of a fall.
  Event last_event = Event::none;
  /// Per press while grasped (those of error_deg, in the same order).
  std::vector<PressRecord> press_records;
  GraspContact at_grasp;
  /// The hand-over let go this long after the core grasped (negative: before it; NaN: never).
  double released_after_grasp_s = 0.0;
  /// The largest normal force a fingertip pad bore from the grasp on, sustained over 10 ms
  /// (sim::PadTruth::sustained_force_n), by the truth: how far closing and the grip overshot.
  double max_pad_force_n = 0.0;
  /// The same, of a single physics step: the solver's peaks, as when a finger meets the
  /// hand-over fixture, which puts the object back where it was held each step.
  double max_pad_peak_n = 0.0;
};

/// The core's protections, each off only for the control experiment (ManipulationParams).
struct EpisodeOptions {
  bool enforce_friction_check = true;  ///< off: the core executes steps that fail S_G
  bool enforce_pad_edge = true;        ///< off: it turns on contacts at their pads' ends
  bool enforce_slip_handling = true;   ///< off: slips are seen, and nothing reacts to them
};

EpisodeResult run_episode(const EpisodePlan& plan, const EpisodeOptions& options = {});

}  // namespace sdh::robustness
