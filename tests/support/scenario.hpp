// SPDX-License-Identifier: Apache-2.0
#pragma once
// An operator session on the quasi-static plant: the core and the plant stepped together at a
// fixed rate, the operator pressing each key once the core is ready for it.

#include "quasi_static_plant.hpp"

#include "sdh/core.hpp"

#include <functional>
#include <vector>

namespace sdh::test {

/// The operator presses `command` `presses` times, each once the previous one is done.
struct Presses {
  Command command;
  int presses;
};

struct ScenarioStep {
  int step = 0;   ///< control ticks since the start
  int press = 0;  ///< operator presses so far
  Command pressed = Command::none;
  Outputs out{};
  double true_orientation_rad = 0.0;
  bool dropped = false;
};

struct ScenarioSummary {
  bool grasped = false;
  bool dropped = false;  ///< fell from the hand without the operator opening it
  int executed_turns = 0;
  int refused_turns = 0;
  int refusals[16]{};  ///< by Refusal code
  double min_orientation_rad = 0.0;
  double max_orientation_rad = 0.0;
  double max_estimate_error_rad = 0.0;
  bool every_move_passed_friction = true;
};

ScenarioSummary run_scenario(const CoreConfig& config, const SlabObject& object, const std::vector<Presses>& script,
                             double tick_s, const std::function<void(const ScenarioStep&)>& on_step = {});

}  // namespace sdh::test
