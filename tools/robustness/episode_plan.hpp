#pragma once
// One randomized robustness episode, drawn from a seed: the object between the pads (its kind,
// size, mass, true friction and where it is handed over) and the operator's key presses.

#include "control_messages.hpp"

#include "sdh/sim/scenario.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace sdh::robustness {

/// The object families drawn. A rounded box is a prism whose outline is a box with arcs at the
/// corners; an irregular prism is a convex hexagon with two parallel sides across the grasp.
enum class ObjectFamily { box, cylinder, ellipse, rounded_box, prism };
constexpr int kObjectFamilies = 5;
const char* to_string(ObjectFamily family);

struct EpisodePlan {
  std::uint64_t seed = 0;
  int index = 0;
  ObjectFamily family = ObjectFamily::box;
  sim::Scenario scenario;
  /// One cw or ccw press each; runs of one sense (some of 50 or more), and alternations.
  std::vector<daemon::Verb> presses;
};

/// Episode `index` of the set drawn from `seed`: the same pair always gives the same episode.
EpisodePlan plan_episode(std::uint64_t seed, int index);

/// The height of the object's lowest point in Σ_O, mm.
double lowest_z_mm(const sim::ObjectSpec& object);

/// The plan's object and presses in one line, to reproduce an episode by hand.
std::string describe(const EpisodePlan& plan);

}  // namespace sdh::robustness
