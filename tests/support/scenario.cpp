// SPDX-License-Identifier: Apache-2.0
#include "scenario.hpp"

#include <algorithm>
#include <cmath>

namespace sdh::test {

namespace {
bool ready_for_operator(State s) { return s == State::init || s == State::grasp; }
}  // namespace

ScenarioSummary run_scenario(const CoreConfig& config, const SlabObject& object, const std::vector<Presses>& script,
                             double tick_s, const std::function<void(const ScenarioStep&)>& on_step) {
  Core core(config);
  QuasiStaticPlant plant(config.hand, object, {config.params.open_pose, config.params.open_pose});
  ScenarioSummary summary;
  ScenarioStep record;
  Inputs in;

  bool released = false;
  double truth_at_grasp = 0.0;
  std::size_t phase = 0;
  int pressed_in_phase = 0;
  constexpr int kMaxTicks = 2'000'000;
  for (int tick = 0; tick < kMaxTicks && phase < script.size(); ++tick) {
    in.time_s = tick * tick_s;
    in.joints = plant.joints();
    in.contacts = plant.contacts();
    in.command = Command::none;
    // The truth the readings above correspond to, from the moment the core took the grasp (the
    // estimate's reference) rather than from the plant's first touch.
    const double truth_before_step = plant.orientation_rad();
    // One key per tick at most, and only once the previous one has been dealt with.
    if (ready_for_operator(core.state()) && tick > 0 && ready_for_operator(record.out.state)) {
      in.command = script[phase].command;
      if (++pressed_in_phase >= script[phase].presses) ++phase, pressed_in_phase = 0;
      ++record.press;
    }
    const Outputs out = core.step(in);
    if (out.targets_changed) plant.command(out.targets);

    if (out.event == Event::grasped) {
      summary.grasped = true;
      truth_at_grasp = truth_before_step;
    }
    const double truth_now = truth_before_step - truth_at_grasp;
    // Letting go after the operator opened is a release, not a fall.
    released = released || in.command == Command::open;
    summary.dropped = summary.dropped || (plant.dropped() && !released);
    if (out.event == Event::turn_started) {
      ++summary.executed_turns;
      summary.every_move_passed_friction =
          summary.every_move_passed_friction && out.planned_friction && out.planned_friction->holds;
    }
    if (out.event == Event::turn_refused) {
      ++summary.refused_turns;
      ++summary.refusals[static_cast<int>(out.refusal)];
    }
    if (out.grasp_established && out.both_contacts) {
      summary.min_orientation_rad = std::min(summary.min_orientation_rad, out.orientation_rad);
      summary.max_orientation_rad = std::max(summary.max_orientation_rad, out.orientation_rad);
      summary.max_estimate_error_rad =
          std::max(summary.max_estimate_error_rad, std::abs(out.orientation_rad - truth_now));
    }
    record.step = tick;
    record.pressed = in.command;
    record.out = out;
    record.true_orientation_rad = truth_now;
    record.dropped = plant.dropped();
    if (on_step) on_step(record);
  }
  return summary;
}

}  // namespace sdh::test
