// SPDX-License-Identifier: Apache-2.0
#include "joint_link.hpp"

#include <algorithm>
#include <cmath>

namespace sdh::daemon {

namespace {

using sdh2::Command;
using sdh2::Outcome;

// Tags say what a result answers: a bring-up step, or one part of a cycle.
constexpr std::uint32_t kTagBringup = 0x100;
constexpr std::uint32_t kTagTargets = 1;
constexpr std::uint32_t kTagMove = 2;
constexpr std::uint32_t kTagPosition = 3;
// prepare(): power, then the base's targets and move.
constexpr std::uint32_t kTagPower = 4;
constexpr std::uint32_t kTagBaseTargets = 5;
constexpr std::uint32_t kTagBaseMove = 6;

/// A failed bring-up is tried again after this: an absent hand is asked once a second.
constexpr double kBringupRetry_s = 1.0;
/// Exchange polls per call at most: a burst of replies decides a few requests, each of which may
/// queue the next.
constexpr int kRoundsPerPoll = 8;

bool all_values(const sdh2::Reply& reply) {
  if (reply.value_count < sdh2::kAxisCount || reply.non_finite_mask != 0) return false;
  return std::all_of(reply.values.begin(), reply.values.begin() + sdh2::kAxisCount,
                     [](double v) { return std::isfinite(v); });
}

bool same(const OpposedJoints& a, const OpposedJoints& b) {
  for (int f = 0; f < kFingers; ++f) {
    if (a[f].proximal_rad != b[f].proximal_rad || a[f].distal_rad != b[f].distal_rad) return false;
  }
  return true;
}

SdhAxesDeg axes_of(const sdh2::Reply& reply) {
  SdhAxesDeg axes{};
  std::copy_n(reply.values.begin(), axes.size(), axes.begin());
  return axes;
}

}  // namespace

JointLink::JointLink(const JointLinkConfig& config) : config_(config), exchange_(config.exchange) {}

void JointLink::set_targets(const OpposedJoints& targets) {
  wanted_ = targets;
  have_wanted_ = true;
  ++progress_.set;
}

void JointLink::hold() {
  have_wanted_ = false;
  if (axes_ == AxesState::powering) axes_ = AxesState::off;
}

void JointLink::prepare() {
  if (phase_ != LinkPhase::up || axes_ != AxesState::off) return;
  axes_ = AxesState::powering;
  power_sent_ = false;
}

bool JointLink::base_opposed() const {
  return angles_deg_ &&
         std::abs((*angles_deg_)[kBaseRotationAxis] - kOpposedBaseRotationDeg) <= config_.base_tolerance_deg;
}

bool JointLink::targets_pending() const { return have_wanted_ && !(have_sent_ && same(wanted_, sent_)); }

std::optional<HandError> JointLink::take_hand_error() {
  std::optional<HandError> error = hand_error_;
  hand_error_.reset();
  return error;
}

void JointLink::poll(double now_s, link::ByteChannel& channel, bool start_cycle) {
  const bool connected = channel.connected();
  if (!connected) {
    phase_ = LinkPhase::down;
    was_connected_ = false;
    return;
  }
  if (!was_connected_) begin_bringup();
  was_connected_ = true;
  if (retry_at_s_ >= 0.0 && now_s >= retry_at_s_) begin_bringup();

  // The exchange hands back one result per poll. Each round takes what a reply decided, and the
  // next round puts what it queued (the `m` after its `p`, the next bring-up step, the next cycle)
  // on the line at once: a request waits for nothing but the reply before it, and none waits
  // for the next call.
  for (int round = 0; round < kRoundsPerPoll; ++round) {
    const std::optional<sdh2::Result> result = exchange_.poll(now_s, channel);
    note_targets_sent();
    if (result) {
      on_result(*result, now_s);
    } else if (start_cycle && phase_ == LinkPhase::up && exchange_.idle()) {
      submit_cycle(now_s);
    } else {
      break;
    }
  }
}

void JointLink::note_targets_sent() {
  if (sending_generation_ > progress_.sent && exchange_.outstanding_tag() == kTagTargets) {
    progress_.sent = sending_generation_;
    progress_.sent_s = exchange_.sent_s();
  }
}

void JointLink::begin_bringup() {
  // A fresh exchange: requests queued for the previous connection mean nothing to this one.
  exchange_ = sdh2::Exchange(config_.exchange);
  exchange_.request_resync();
  phase_ = LinkPhase::bringup;
  retry_at_s_ = -1.0;
  silent_requests_ = 0;
  have_wanted_ = false;  // targets meant for the old connection are not the new one's business
  have_sent_ = false;
  move_end_s_ = 0.0;
  axes_ = AxesState::off;  // until the hand says otherwise: it may have been switched off and on
  step_ = Step::ver;
  ++counters_.bringups;
  submit_step();
}

void JointLink::bringup_failed(double now_s) { retry_at_s_ = now_s + kBringupRetry_s; }

void JointLink::submit_step() {
  const std::uint32_t tag = kTagBringup + static_cast<std::uint32_t>(step_);
  SdhAxesDeg values{};
  switch (step_) {
    case Step::ver: exchange_.submit(sdh2::ascii_read_request(Command::ver, tag)); return;
    case Step::p_min: exchange_.submit(sdh2::ascii_read_request(Command::p_min, tag)); return;
    case Step::p_max: exchange_.submit(sdh2::ascii_read_request(Command::p_max, tag)); return;
    case Step::vlim: exchange_.submit(sdh2::ascii_read_request(Command::vlim, tag)); return;
    case Step::alim: exchange_.submit(sdh2::ascii_read_request(Command::alim, tag)); return;
    case Step::held_targets: exchange_.submit(sdh2::binary_read_request(Command::p, tag)); return;
    case Step::position: exchange_.submit(sdh2::binary_read_request(Command::pos, tag)); return;
    case Step::power_state: exchange_.submit(sdh2::ascii_read_request(Command::power, tag)); return;
    case Step::controller: {
      const double pose[] = {static_cast<double>(sdh2::Controller::pose)};
      exchange_.submit(sdh2::ascii_write_request(Command::con, pose, tag));
      return;
    }
    case Step::profile: {
      const double ramp[] = {static_cast<double>(sdh2::VelocityProfile::ramp)};
      exchange_.submit(sdh2::ascii_write_request(Command::vp, ramp, tag));
      return;
    }
    case Step::velocities:
      for (std::size_t a = 0; a < values.size(); ++a) {
        const double wanted = a == kBaseRotationAxis ? config_.base_velocity_deg_s : config_.finger_velocity_deg_s;
        values[a] = std::min(wanted, velocity_limits_deg_s_[a]);
      }
      move_velocities_deg_s_ = values;
      exchange_.submit(sdh2::binary_write_request(Command::v, values, tag));
      return;
    case Step::accelerations:
      for (std::size_t a = 0; a < values.size(); ++a) {
        const double wanted =
            a == kBaseRotationAxis ? config_.base_acceleration_deg_s2 : config_.finger_acceleration_deg_s2;
        values[a] = std::min(wanted, acceleration_limits_deg_s2_[a]);
      }
      exchange_.submit(sdh2::binary_write_request(Command::a, values, tag));
      return;
    case Step::done: return;
  }
}

bool JointLink::take_bringup_reply(const sdh2::Reply& reply) {
  switch (step_) {
    case Step::ver: {
      const std::string_view text = reply.text_view();
      version_length_ = std::min(text.size(), version_.size());
      std::copy_n(text.begin(), version_length_, version_.begin());
      return version_length_ > 0;
    }
    case Step::p_min: return all_values(reply) && (min_deg_ = axes_of(reply), true);
    case Step::p_max: return all_values(reply) && (max_deg_ = axes_of(reply), true);
    case Step::vlim: return all_values(reply) && (velocity_limits_deg_s_ = axes_of(reply), true);
    case Step::alim: return all_values(reply) && (acceleration_limits_deg_s2_ = axes_of(reply), true);
    case Step::held_targets:
      if (!all_values(reply)) return false;
      command_deg_ = axes_of(reply);
      held_targets_ = planar_from_axes_deg(command_deg_);
      command_deg_[kBaseRotationAxis] = kOpposedBaseRotationDeg;
      return true;
    case Step::position:
      if (!all_values(reply)) return false;
      angles_deg_ = axes_of(reply);
      return true;
    case Step::power_state:
      if (!all_values(reply)) return false;
      all_powered_ = std::all_of(reply.values.begin(), reply.values.begin() + sdh2::kAxisCount,
                                 [](double on) { return on >= 0.5; });
      return true;
    default: return true;  // settings: the reply only confirms them
  }
}

void JointLink::on_result(const sdh2::Result& result, double now_s) {
  if (result.outcome != Outcome::no_reply) ++counters_.exchanges;
  if (result.outcome == Outcome::firmware_error) {
    ++counters_.hand_errors;
    hand_error_ = HandError{result.command, result.firmware_code};
  } else if (result.outcome == Outcome::no_reply) {
    ++counters_.failed_requests;
  }
  silent_requests_ = result.outcome == Outcome::no_reply ? silent_requests_ + 1 : 0;
  if (phase_ == LinkPhase::up && silent_requests_ >= kSilentCyclesForBringup) return begin_bringup();

  if (result.tag >= kTagBringup) {
    if (phase_ != LinkPhase::bringup || result.tag != kTagBringup + static_cast<std::uint32_t>(step_)) return;
    if (result.outcome != Outcome::completed || !take_bringup_reply(result.reply)) return bringup_failed(now_s);
    if (step_ == Step::position) {
      reading_s_ = now_s;
      reading_gate_.restart();
      reading_gate_.take(*angles_deg_, now_s, JointReadingGate::Motion{});
    }
    step_ = static_cast<Step>(static_cast<std::uint8_t>(step_) + 1);
    if (step_ == Step::done) {
      phase_ = LinkPhase::up;
      moved_command_deg_ = command_deg_;
      // A hand found working (powered, opposed) is left so: a grasp it holds goes on at once.
      axes_ = all_powered_ && base_opposed() ? AxesState::ready : AxesState::off;
    } else {
      submit_step();
    }
    return;
  }

  const bool preparing = result.tag == kTagPower || result.tag == kTagBaseTargets || result.tag == kTagBaseMove;
  if (preparing && (result.outcome != Outcome::completed || axes_ != AxesState::powering)) {
    // Refused, unanswered, or abandoned by hold(): the axes count as off; the next command
    // prepares them again.
    if (axes_ == AxesState::powering) axes_ = AxesState::off;
    return;
  }
  if (result.outcome != Outcome::completed) return;
  switch (result.tag) {
    case kTagPower:
      if (base_opposed()) {
        axes_ = AxesState::ready;
      } else {
        exchange_.submit(sdh2::binary_write_request(Command::p, command_deg_, kTagBaseTargets));
      }
      break;
    case kTagBaseTargets: exchange_.submit(sdh2::ascii_read_request(Command::m, kTagBaseMove)); break;
    case kTagBaseMove:
      moved_command_deg_ = command_deg_;
      // Ready once the base's move has ended (submit_cycle): a close that started meanwhile would
      // time out with its targets held back behind the move.
      take_move_duration(result.reply, now_s);
      break;
    case kTagTargets:
      // The firmware took the targets; only now may `m` start the move to them, and only when
      // hold() did not come meanwhile. Targets taken without `m` do not move the hand, and the
      // next cycle's `p` replaces them before any `m` goes.
      if (have_wanted_) exchange_.submit(sdh2::ascii_read_request(Command::m, kTagMove));
      break;
    case kTagMove:
      moved_command_deg_ = command_deg_;
      sent_ = sending_;
      have_sent_ = true;
      ++counters_.target_writes;
      take_move_duration(result.reply, now_s);
      progress_.moved = sending_generation_;
      progress_.moved_s = now_s;
      progress_.move_end_s = move_end_s_;
      break;
    case kTagPosition:
      if (all_values(result.reply)) take_reading(axes_of(result.reply), now_s);
      break;
    default: break;
  }
}

void JointLink::take_reading(const SdhAxesDeg& angles, double now_s) {
  if (!reading_gate_.take(angles, now_s, possible_motion(now_s))) return;
  angles_deg_ = angles;
  reading_s_ = now_s;
  ++counters_.readings;
}

JointReadingGate::Motion JointLink::possible_motion(double now_s) const {
  // A move's end by `m` is the firmware's plan; the fingers reach it a little later.
  constexpr double kMoveEndAllowance_s = 0.2;
  const bool moving = targets_pending() || axes_ == AxesState::powering || now_s < move_end_s_ + kMoveEndAllowance_s;
  JointReadingGate::Motion motion;
  motion.limit_speed_deg_s = velocity_limits_deg_s_;
  if (!moving) return motion;
  motion.speed_deg_s = move_velocities_deg_s_;
  motion.from_targets_deg = &moved_command_deg_;
  motion.to_targets_deg = &command_deg_;
  return motion;
}

void JointLink::take_move_duration(const sdh2::Reply& reply, double now_s) {
  // `m` answers with the move's duration; the next targets wait for it to end (re-targeting a
  // move jerks on older firmware). A duration no move can have is not waited for: believed, one
  // reply of 100000 s would hold every later target back for good.
  if (const double duration_s = reply.values[0]; duration_s >= 0.0 && duration_s <= kLongestMove_s) {
    move_end_s_ = now_s + duration_s;
  } else {
    move_end_s_ = now_s;
    ++counters_.implausible_durations;
  }
}

void JointLink::submit_cycle(double now_s) {
  if (axes_ == AxesState::powering) {
    if (!power_sent_) {
      power_sent_ = true;  // the base's targets and move follow from the replies
      SdhAxesDeg on{};
      on.fill(1.0);
      exchange_.submit(sdh2::binary_write_request(Command::power, on, kTagPower));
      return;
    }
    // The base's move is under way (the link is idle only between its replies' end and this):
    // readings go on until it has ended.
    if (now_s >= move_end_s_) axes_ = AxesState::ready;
  }
  if (axes_ == AxesState::ready && have_wanted_ && (!have_sent_ || !same(wanted_, sent_)) && now_s >= move_end_s_ &&
      !hand_error_) {
    // `p` alone: its reply queues the `m`, so the two go back to back and the next cycle's `pos`
    // follows them. A refusal not yet taken by the tick holds targets back: it latches a fault.
    sending_ = wanted_;
    sending_generation_ = progress_.set;
    axes_deg_from_planar(sending_, command_deg_);
    exchange_.submit(sdh2::binary_write_request(Command::p, command_deg_, kTagTargets));
    return;
  }
  exchange_.submit(sdh2::binary_read_request(Command::pos, kTagPosition));
}

}  // namespace sdh::daemon
