// SPDX-License-Identifier: Apache-2.0
#include "episode.hpp"

#include "lockstep_rig.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>

namespace sdh::robustness {
namespace {

using daemon::Verb;

/// Episodes run on several threads; MuJoCo 2.2 does not document its XML compiler as safe to
/// run concurrently, so models are built one at a time (stepping them is independent).
std::unique_ptr<lockstep::LockstepRig> make_rig(const EpisodePlan& plan, const EpisodeOptions& options) {
  static std::mutex building;
  daemon::DaemonConfig config;
  config.core.params.enforce_friction_check = options.enforce_friction_check;
  config.core.params.enforce_pad_edge = options.enforce_pad_edge;
  config.core.params.enforce_slip_handling = options.enforce_slip_handling;
  // The carry grip is the grip for an unknown weight; without slip handling there is none.
  if (!options.enforce_slip_handling) config.core.params.carry_force_n = 0.0;
  const std::lock_guard<std::mutex> lock(building);
  return std::make_unique<lockstep::LockstepRig>(plan.scenario, config, sim::Sdh2ServerConfig{}, plan.sim);
}

class Episode {
 public:
  Episode(const EpisodePlan& plan, const EpisodeOptions& options) : plan_(plan), rig_(make_rig(plan, options)) {
    rig_->after_tick = [this] { watch(rig_->control->last_outputs()); };
  }

  EpisodeResult run() {
    if (!grasp()) return finish(rig_->dropped() ? Ending::dropped_closing : Ending::not_grasped);
    if (plan_.wait_for_release && !rig_->simulator.truth().released) {
      // An operator sees the person let go before turning; the patience bounds the wait.
      rig_->run_until(kCarryWaitS, [&] { return rig_->simulator.truth().released; });
      if (rig_->dropped()) return finish(Ending::fell_at_release);
      if (!rig_->simulator.truth().released) return finish(Ending::not_carried);
      // Settled for a moment in the pads: a slip when let go shows before the first press.
      rig_->run_for(0.2);
      if (rig_->dropped()) return finish(Ending::fell_at_release);
    }
    for (const Verb verb : plan_.presses) {
      before_press();
      if (!press(verb)) return finish(Ending::stuck);
      ++result_.presses_made;
      if (rig_->dropped()) return finish(Ending::fell);
      judge();
    }
    // A slip started by the last press shows within a second of holding.
    rig_->run_for(1.0);
    return finish(rig_->dropped() ? Ending::fell : Ending::completed);
  }

 private:
  bool grasp() {
    if (!rig_->run_until(20.0, [&] { return rig_->control->ready(); })) return false;
    const auto reply = rig_->request(Verb::close);
    if (!reply || !reply->ok) return false;
    // Longer than the core's close timeout, so that the core says how closing ended.
    const double timeout_s = rig_->config.core.params.close_timeout_s + 1.0;
    const auto ended = [&] {
      const Event e = result_.last_event;
      return rig_->state() == State::grasp || rig_->dropped() || e == Event::nothing_grasped ||
             e == Event::close_timeout;
    };
    return rig_->run_until(timeout_s, ended) && rig_->state() == State::grasp;
  }

  /// One key press, done when the daemon has no step waiting and the core is idle again (or the
  /// object is gone: after a loss the core waits in init).
  bool press(Verb verb) {
    const auto reply = rig_->request(verb, 1);
    if (!reply) return false;
    return rig_->run_until(10.0, [&] {
      const State s = rig_->state();
      return rig_->dropped() || (rig_->control->queued_steps() == 0 && (s == State::grasp || s == State::init));
    });
  }

  void before_press() {
    press_events_ = 0;
    press_slip_kinds_ = 0;
    press_slip_mm_ = {};
    press_cone_use_ = 0.0;
    press_turn_deg_ = 0.0;
    press_refusal_ = Refusal::none;
    before_truth_deg_ = rad_to_deg(rig_->simulator.truth().object_angle_rad);
    before_estimate_deg_ = rig_->telemetry().orientation_deg;
  }

  void judge() {
    if (rig_->state() != State::grasp) return;
    const double truth_deg = rad_to_deg(rig_->simulator.truth().object_angle_rad);
    const double rotation_deg = truth_deg - grasped_truth_deg_;
    const double estimate_deg = rig_->telemetry().orientation_deg;
    result_.error_deg.push_back(std::abs(estimate_deg - rotation_deg));
    result_.press_records.push_back(PressRecord{
        result_.presses_made - 1, estimate_deg - before_estimate_deg_, truth_deg - before_truth_deg_, press_events_,
        press_slip_kinds_, std::max(press_slip_mm_[0], press_slip_mm_[1]), std::abs(estimate_deg - rotation_deg),
        rig_->telemetry().orientation_uncertainty_deg, rig_->telemetry().orientation_trusted, press_cone_use_,
        press_turn_deg_, press_refusal_, slip_seen_mm_});
    slip_seen_mm_ = 0.0;
    result_.min_rotation_deg = std::min(result_.min_rotation_deg, rotation_deg);
    result_.max_rotation_deg = std::max(result_.max_rotation_deg, rotation_deg);
  }

  void watch(const Outputs& out) {
    const sim::GroundTruth& truth = rig_->simulator.truth();
    if (released_at_s_ < 0.0 && truth.released) {
      released_at_s_ = rig_->now_s;
      if (grasped_at_s_ >= 0.0) result_.released_after_grasp_s = released_at_s_ - grasped_at_s_;
    }
    if (out.event != Event::none) result_.last_event = out.event;
    press_events_ |= 1u << static_cast<unsigned>(out.event);
    if (out.slip.detected()) {
      press_events_ |= 1u << static_cast<unsigned>(Event::slip);
      press_slip_kinds_ |= 1u << static_cast<unsigned>(out.slip.kind);
      slip_seen_mm_ += out.slip.distance_mm;
    }
    // The truth's slip speed sampled each control tick: what the pads would feel as shear.
    const double tick_s = 1.0 / rig_->config.loop_rate_hz;
    press_slip_mm_[0] += truth.pads[1].slip_mm_s * tick_s;
    press_slip_mm_[1] += truth.pads[3].slip_mm_s * tick_s;
    if (out.event == Event::grasped) {
      slip_seen_mm_ = 0.0;  // the core's uncertainty starts afresh at the grasp
      grasped_truth_deg_ = rad_to_deg(truth.object_angle_rad);
      grasped_at_s_ = rig_->now_s;

      result_.released_after_grasp_s =
          released_at_s_ < 0.0 ? std::numeric_limits<double>::quiet_NaN() : released_at_s_ - grasped_at_s_;
    }
    // A pad's contact comes and goes from one physics step to the next: over the first 0.1 s
    // of the grasp, each pad's largest force and where the distal pads had it.
    if (grasped_at_s_ >= 0.0 && rig_->now_s <= grasped_at_s_ + 0.1) {
      GraspContact& g = result_.at_grasp;
      for (std::size_t f = 0; f < 2; ++f) {
        g.proximal_n[f] = std::max(g.proximal_n[f], truth.pads[2 * f].normal_force_n);
        if (truth.pads[2 * f + 1].normal_force_n > g.distal_n[f]) {
          g.distal_n[f] = truth.pads[2 * f + 1].normal_force_n;
          g.distal_along_mm[f] = truth.pads[2 * f + 1].along_mm;
        }
      }
    }
    if (grasped_at_s_ >= 0.0) {
      result_.max_pad_force_n =
          std::max({result_.max_pad_force_n, truth.pads[1].sustained_force_n, truth.pads[3].sustained_force_n});
      result_.max_pad_peak_n =
          std::max({result_.max_pad_peak_n, truth.pads[1].normal_force_n, truth.pads[3].normal_force_n});
    }
    if (out.event == Event::turn_started) {
      ++result_.turns_executed;
      press_turn_deg_ += rad_to_deg(rig_->config.core.params.turn_step_rad);
      if (out.planned_friction) {
        const FrictionCheck& f = *out.planned_friction;
        press_cone_use_ = std::max(f.normal_angle_rad[0], f.normal_angle_rad[1]) / f.cone_half_angle_rad;
      }
    }
    if (out.event == Event::turn_refused) {
      ++result_.refusals[static_cast<std::size_t>(out.refusal)];
      press_refusal_ = out.refusal;
    }
  }

  EpisodeResult finish(Ending ending) {
    result_.ending = ending;
    result_.simulated_s = rig_->now_s;
    return result_;
  }

  const EpisodePlan& plan_;
  std::unique_ptr<lockstep::LockstepRig> rig_;
  EpisodeResult result_;
  double grasped_truth_deg_ = 0.0;
  double grasped_at_s_ = -1.0;
  double released_at_s_ = -1.0;
  double before_truth_deg_ = 0.0;
  double before_estimate_deg_ = 0.0;
  std::uint32_t press_events_ = 0;
  std::uint32_t press_slip_kinds_ = 0;
  std::array<double, 2> press_slip_mm_{};  ///< each distal pad's true slip over the press
  double press_cone_use_ = 0.0;
  double press_turn_deg_ = 0.0;
  Refusal press_refusal_ = Refusal::none;
  double slip_seen_mm_ = 0.0;  ///< the slips the core saw since the last judged press
};

}  // namespace

const char* to_string(Ending ending) {
  switch (ending) {
    case Ending::completed: return "completed";
    case Ending::fell: return "fell";
    case Ending::not_grasped: return "not_grasped";
    case Ending::dropped_closing: return "dropped_closing";
    case Ending::stuck: return "stuck";
    case Ending::fell_at_release: return "fell_at_release";
    case Ending::not_carried: return "not_carried";
  }
  return "?";
}

double PressRecord::slip_deg() const { return std::abs(true_deg - estimated_deg); }

EpisodeResult run_episode(const EpisodePlan& plan, const EpisodeOptions& options) {
  return Episode(plan, options).run();
}

}  // namespace sdh::robustness
