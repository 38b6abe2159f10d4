// SPDX-License-Identifier: Apache-2.0
#pragma once
// One randomized robustness episode, drawn from a seed: the object between the pads (its kind,
// size, mass, true friction and where it is handed over), the emulator's hand-over, and the
// operator's key presses.

#include "control_messages.hpp"

#include "sdh/sim/scenario.hpp"
#include "sdh/sim/simulator.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace sdh::robustness {

/// Which set of episodes a seed draws.
///
/// - v1: the first draw, kept so that its figures stay reproducible: the same random stream
///   gives the same episodes for a seed and an index, with the hand-over that let go at a touch
///   (SimConfig::trial_release false). Five families, 27–40 mm across, 15–60 g, μ_true 0.45–0.9.
/// - wide: objects nobody tuned the controller to: nine families, 12–56 mm across, 15–300 g
///   (log-uniform), μ_true 0.40–0.9, pinched above and below the centre of mass, and the
///   hand-over that lets go once a trial release shows the hand carrying the object, or after
///   its patience anyway (SimConfig's defaults).
enum class Draw { v1, wide };
const char* to_string(Draw draw);

/// The object families drawn; v1 draws the first five. A rounded box is a prism whose outline is
/// a box with arcs at the corners; an irregular prism a convex hexagon with two parallel sides
/// across the grasp; a polygon a regular 6- to 8-sided rod; a D-profile a disc cut by a flat,
/// one pad on the flat and one on the round; a wedge a trapezoid whose sides facing the pads
/// taper; a tall bar a box 2–4 times as tall as it is wide.
enum class ObjectFamily { box, cylinder, ellipse, rounded_box, prism, polygon, d_profile, wedge, tall_bar };
constexpr int kObjectFamilies = 9;
constexpr int kV1ObjectFamilies = 5;
const char* to_string(ObjectFamily family);

struct EpisodePlan {
  std::uint64_t seed = 0;
  int index = 0;
  Draw draw = Draw::wide;
  ObjectFamily family = ObjectFamily::box;
  sim::Scenario scenario;
  /// The emulator's configuration: the hand-over fixture differs between the draws.
  sim::SimConfig sim;
  /// Whether the operator waits, after the grasp, until the hand-over has let go before the
  /// first press (wide). v1's operator pressed as soon as the core had grasped; its hand-over
  /// let go at a touch, so it had nearly always let go by then.
  bool wait_for_release = false;
  /// wide, flat-sided objects: where the pads meet the object, above (+) or below (−) its
  /// centre of mass, mm; NaN where the draw did not choose it (v1, curved sides).
  double pinch_above_centre_mm = 0.0;
  /// One cw or ccw press each; runs of one sense (some of 50 or more), and alternations.
  std::vector<daemon::Verb> presses;
};

/// Episode `index` of the set drawn from `seed`: the same triple always gives the same episode.
EpisodePlan plan_episode(std::uint64_t seed, int index, Draw draw = Draw::wide);

/// The height of the object's lowest point in Σ_O, mm.
double lowest_z_mm(const sim::ObjectSpec& object);

/// The plan's object and presses in one line, to reproduce an episode by hand.
std::string describe(const EpisodePlan& plan);

}  // namespace sdh::robustness
