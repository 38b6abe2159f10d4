#pragma once
// One robustness episode on the lockstep rig: the object is handed over, grasped, and turned by
// the plan's presses, each once the previous one has finished; the emulator's ground truth,
// which the daemon never sees, judges it.

#include "episode_plan.hpp"

#include "sdh/codes.hpp"

#include <array>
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
  stuck,        ///< a press was not finished within 10 simulated seconds
};
const char* to_string(Ending ending);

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
};

/// The core's protections, each off only for the control experiment (ManipulationParams).
struct EpisodeOptions {
  bool enforce_friction_check = true;  ///< off: the core executes steps that fail S_G
  bool enforce_pad_edge = true;        ///< off: it turns on contacts at their pads' ends
  bool enforce_slip_handling = true;   ///< off: slips are seen, and nothing reacts to them
};

EpisodeResult run_episode(const EpisodePlan& plan, const EpisodeOptions& options = {});

}  // namespace sdh::robustness
