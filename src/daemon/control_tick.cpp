// SPDX-License-Identifier: Apache-2.0
#include "control_tick.hpp"

#include "joint_exchange.hpp"

#include "sdh/sdh_axes.hpp"

#include <cmath>
#include <limits>

namespace sdh::daemon {

namespace {

/// Reports go out about four times a second: enough for `status`, cheap for the thread.
constexpr double kReportsPerSecond = 4.0;
/// Requests answered per tick at most, so a flood of commands cannot stretch a tick.
constexpr int kMaxRequestsPerTick = 16;
/// A measured angle this far past a limit is a fault; encoders read a little past a limit the
/// axis was driven against.
constexpr double kJointLimitTolerance_deg = 0.5;

JointLinkConfig joint_config(const DaemonConfig& config) {
  JointLinkConfig j;
  j.exchange = joint_exchange_config(config.joints.transport);
  return j;
}

TactileLinkConfig tactile_config(const DaemonConfig& config) {
  TactileLinkConfig t;
  t.distal_pad = config.core.hand.distal_pad;
  t.calibration = config.core.tactile;
  t.pad_scale = config.pad_scale;
  t.controller_threshold = config.controller_threshold;
  return t;
}

bool holding(State state) {
  return state == State::grasp || state == State::turn_cw || state == State::turn_ccw || state == State::move;
}

Command turn_of(Verb verb) { return verb == Verb::cw ? Command::turn_cw : Command::turn_ccw; }

std::size_t recorder_capacity(const DaemonConfig& config) {
  return static_cast<std::size_t>(std::ceil(config.recorder_seconds * config.loop_rate_hz));
}

}  // namespace

ControlTick::ControlTick(const DaemonConfig& config, ControlQueues& queues)
    : config_(config),
      queues_(queues),
      core_(config.core),
      joint_link_(joint_config(config)),
      tactile_link_(tactile_config(config)),
      turns_(config.max_queued_steps),
      recorder_(recorder_capacity(config)) {}

void ControlTick::run(double now_s, LinkIo joints, LinkIo tactile) {
  ++counters_.ticks;
  // A controller in bus-off is known before anything goes out: nothing waiting may follow it,
  // not even the `m` of a `p` whose reply this poll takes.
  if (joints.bus_off || tactile.bus_off) joint_link_.hold();
  // Replies only: a cycle started now would hold back the targets the core computes below.
  joint_link_.poll(now_s, joints.channel, /*start_cycle=*/false);
  tactile_link_.poll(now_s, tactile.channel);
  const std::optional<HandError> hand_refusal = joint_link_.take_hand_error();
  if (hand_refusal) last_hand_error_ = *hand_refusal;

  recording_ = recorder_.recording();
  dump_due_.reset();
  dump_request_.reset();

  const Inputs fresh = make_inputs(now_s);
  if (!ready_ && joint_link_.phase() == LinkPhase::up && tactile_link_.has_contacts()) ready_ = true;
  latch(present_causes(now_s, joints, tactile, hand_refusal.has_value()));

  const std::optional<CoreRequest> core_request = take_requests();
  Inputs in = fresh;
  if (core_request) {
    in.command = core_request->command;
    if (in.command == Command::open) cancel_turns();
  } else if (ready_ && faults_.empty() && core_.state() == State::grasp) {
    if (const std::optional<Command> turn = turns_.pop()) in.command = *turn;
  }

  std::uint8_t record_flags = 0;
  OpposedJoints held_targets{};
  const bool stepping = ready_ && may_step(in.command);
  if (stepping) {
    record_flags |= kStepped;
    if (fresh_core_) {
      // A new core (start-up, or a clear): it takes over a grasp the firmware holds.
      fresh_core_ = false;
      record_flags |= kFreshCore;
      held_targets = joint_link_.firmware_targets();
      if (core_.resume_grasp(in, held_targets)) {
        resumed_grasp_ = true;
        record_flags |= kResumed;
      }
    } else if (recording_) {
      recorder_.checkpoint(core_);  // the core as this step finds it, when a copy is due
    }
    last_out_ = core_.step(in);
    if (last_out_.event == Event::object_lost) want_dump(DumpCause::object_lost);
    ++counters_.core_steps;
    if (last_out_.targets_changed) joint_link_.set_targets(last_out_.targets);
    if (last_out_.event == Event::turn_refused || !holding(last_out_.state)) cancel_turns();
  } else {
    joint_link_.hold();  // nothing computed before the fault goes out during it
    // What the last step reported happened then, not now.
    last_out_.command = Command::none;
    last_out_.event = Event::none;
    last_out_.refusal = Refusal::none;
  }

  // One taken with the axes off was answered then; a refusal now is in the telemetry's refusal.
  if (core_request && core_request->answer) {
    OperatorReply r = reply_to(*core_request->answer);
    if (last_out_.refusal != Refusal::none) {
      r.ok = false;
      r.error = CommandError::refused;
      r.refusal = last_out_.refusal;
    }
    reply(r);
  }
  // The targets computed now leave now when the line is free, else as soon as it is.
  joint_link_.poll(now_s, joints.channel);
  track_pace(now_s, stepping && (in.command == Command::turn_cw || in.command == Command::turn_ccw));
  publish(in, now_s, joints, tactile);
  record(in, now_s, joints, tactile, record_flags, held_targets);
  if (++ticks_since_report_ >= static_cast<std::uint64_t>(config_.loop_rate_hz / kReportsPerSecond)) {
    ticks_since_report_ = 0;
    report(now_s);
  }
}

void ControlTick::serve_links(double now_s, LinkIo joints, LinkIo tactile) {
  if (joints.bus_off || tactile.bus_off) joint_link_.hold();
  joint_link_.poll(now_s, joints.channel);
}

Inputs ControlTick::make_inputs(double now_s) const {
  Inputs in;
  in.time_s = now_s;
  in.targets_pending = joint_link_.targets_pending();
  // The end of the move `m` started, by the duration it answered (timed from its reply, a reply's
  // latency after the hand began): with it the core ends a turn step when the hand is done, not
  // after a settle window.
  if (const TargetsProgress& progress = joint_link_.progress(); progress.moved > 0) {
    in.move_ends_in_s = progress.move_end_s - now_s;
  }
  constexpr double kNever = std::numeric_limits<double>::infinity();
  if (const auto& angles = joint_link_.angles_deg()) {
    in.joints = planar_from_axes_deg(*angles);
    in.joints_age_s = now_s - joint_link_.reading_s();
  } else {
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    in.joints = {FingerJoints{kNaN, kNaN}, FingerJoints{kNaN, kNaN}};
    in.joints_age_s = kNever;
  }
  if (tactile_link_.has_contacts()) {
    in.contacts = tactile_link_.contacts();
    in.tactile_age_s = now_s - tactile_link_.contacts_s();
  } else {
    in.tactile_age_s = kNever;
  }
  return in;
}

FaultSet ControlTick::present_causes(double now_s, const LinkIo& joints, const LinkIo& tactile,
                                     bool hand_refused) const {
  FaultSet causes;
  if (joints.bus_off || tactile.bus_off) causes.add(Fault::bus_off);
  // Timeouts count only once a link has delivered: before that the hand is still coming up.
  if (joint_link_.angles_deg() && now_s - joint_link_.reading_s() > config_.joint_link_timeout_s) {
    causes.add(Fault::hand_link_timeout);
  }
  if (tactile_link_.has_contacts() && now_s - tactile_link_.contacts_s() > config_.tactile_stale_s) {
    causes.add(Fault::tactile_stale);
  }
  if (2 * joint_link_.reading_gate().rejected_in_window() > kRejectionWindow) {
    causes.add(Fault::joint_readings_implausible);
  }
  if (2 * tactile_link_.frame_gate().rejected_in_window() > kTactileRejectionWindow) {
    causes.add(Fault::tactile_frames_implausible);
  }
  if (hand_refused) causes.add(Fault::hand_error);  // momentary: latched now, and clear finds it gone
  if (ready_ && joint_link_.angles_deg()) {
    const SdhAxesDeg& angles = *joint_link_.angles_deg();
    for (const auto& finger : kFingerAxes) {
      for (const int axis : finger) {
        if (angles[axis] < joint_link_.min_angles_deg()[axis] - kJointLimitTolerance_deg ||
            angles[axis] > joint_link_.max_angles_deg()[axis] + kJointLimitTolerance_deg) {
          causes.add(Fault::joint_limit);
        }
      }
    }
  }
  return causes;
}

void ControlTick::latch(FaultSet causes) {
  causes_ = causes;
  const FaultSet before = faults_;
  const bool was_clear = faults_.empty();
  for (const Fault fault : kAllFaults) {
    if (causes.has(fault)) faults_.add(fault);
  }
  if (was_clear && !faults_.empty()) cancel_turns();
  for (const Fault fault : kAllFaults) {
    if (causes.has(fault) && !before.has(fault)) want_dump(DumpCause::fault);
  }
}

std::optional<ControlTick::CoreRequest> ControlTick::take_requests() {
  std::optional<CoreRequest> for_core;
  if (after_axes_ != Command::none) {
    if (!faults_.empty() || joint_link_.phase() != LinkPhase::up) {
      // A fault or a lost link ends it: the operator sees the fault or the link, and asks again.
      after_axes_ = Command::none;
    } else if (joint_link_.axes() == AxesState::ready) {
      for_core = CoreRequest{after_axes_, std::nullopt};
      after_axes_ = Command::none;
    } else {
      joint_link_.prepare();  // again, when a `power` that got no reply left the axes off
    }
  }
  for (int i = 0; i < kMaxRequestsPerTick; ++i) {
    std::optional<OperatorRequest> request;
    if (deferred_ && for_core) break;  // a second close or open waits: what is behind it waits too
    if (deferred_) {
      request = deferred_;
      deferred_.reset();
    } else {
      request = queues_.requests.try_pop();
      if (request) ++counters_.requests;
    }
    if (!request) break;
    switch (request->verb) {
      case Verb::stop: {
        OperatorReply r = reply_to(*request);
        r.cancelled = turns_.steps();
        cancel_turns();
        after_axes_ = Command::none;
        reply(r);
        break;
      }
      case Verb::clear: answer_clear(*request); break;
      case Verb::dump:
        // Answered by the socket thread once the file is written; busy when it is writing one.
        if (recording_ && !dump_request_) {
          dump_request_ = request->id;
          want_dump(DumpCause::request);
        } else {
          OperatorReply r = reply_to(*request);
          r.ok = false;
          r.error = CommandError::busy;
          reply(r);
        }
        break;
      case Verb::cw:
      case Verb::ccw: answer_turn(*request); break;
      case Verb::close:
      case Verb::open: {
        OperatorReply r = reply_to(*request);
        const Command command = request->verb == Verb::close ? Command::close : Command::open;
        // With the axes off, the axes can be prepared only on a link that is up and with no
        // fault latched (with the axes off the hand holds nothing to let go of).
        const bool axes_ready = joint_link_.axes() == AxesState::ready;
        const bool can_prepare = faults_.empty() && joint_link_.phase() == LinkPhase::up;
        if (!ready_ || !may_step(command) || (!axes_ready && !can_prepare)) {
          r.ok = false;
          r.error = ready_ && !faults_.empty() ? CommandError::faulted : CommandError::not_ready;
          r.faults = faults_;
          reply(r);
          break;
        }
        if (!axes_ready) {
          accept_after_axes(*request, command);
          break;
        }
        if (for_core) {
          // The core takes one command per tick: this one waits for the next. Other requests
          // behind it are still answered now.
          deferred_ = request;
          break;
        }
        for_core = CoreRequest{command, request};
        break;
      }
      default: {  // status, watch and help belong to the socket thread: a bug there if seen here
        OperatorReply r = reply_to(*request);
        r.ok = false;
        r.error = CommandError::unknown_command;
        reply(r);
        break;
      }
    }
  }
  return for_core;
}

void ControlTick::accept_after_axes(const OperatorRequest& request, Command command) {
  // The first motion anyone asked for: bring-up moved nothing, so the axes are powered and the
  // base turned to the opposed posture first (up to 4.5 s). The operator hears at once what
  // will happen rather than after the turn, close to a client's timeout; the latest close or
  // open is the one that runs.
  joint_link_.prepare();
  after_axes_ = command;
  OperatorReply r = reply_to(request);
  r.axes_first = true;
  reply(r);
}

void ControlTick::answer_turn(const OperatorRequest& request) {
  OperatorReply r = reply_to(request);
  r.steps = request.steps;
  r.queued = turns_.steps();
  r.max_queued = turns_.max_steps();
  r.ok = false;
  if (!faults_.empty()) {
    r.error = CommandError::faulted;
    r.faults = faults_;
  } else if (!ready_) {
    r.error = CommandError::not_ready;
  } else if (!holding(core_.state())) {
    r.error = CommandError::refused;
    r.refusal = Refusal::not_grasped;
  } else if (!turns_.push(turn_of(request.verb), request.steps)) {
    r.error = CommandError::queue_full;
  } else {
    r.ok = true;
    r.queued = turns_.steps();
  }
  reply(r);
}

void ControlTick::answer_clear(const OperatorRequest& request) {
  OperatorReply r = reply_to(request);
  const bool had_faults = !faults_.empty();
  FaultSet persisting;
  for (const Fault fault : kAllFaults) {
    if (!faults_.has(fault)) continue;
    if (causes_.has(fault)) {
      persisting.add(fault);
    } else {
      faults_.remove(fault);
    }
  }
  if (!persisting.empty()) {
    r.ok = false;
    r.error = CommandError::fault_persists;
    r.faults = persisting;
  } else if (had_faults) {
    // The core's timers and targets ran on while it was frozen, and the hand may have been
    // restarted meanwhile: a new core starts from what the hand holds now.
    core_ = Core(config_.core);
    fresh_core_ = true;
  }
  reply(r);
}

bool ControlTick::may_step(Command command) const {
  const bool releasing = command == Command::open || core_.state() == State::open;
  return may_move(faults_, releasing, joint_link_carries());
}

bool ControlTick::joint_link_carries() const { return daemon::joint_link_carries(joint_link_.phase(), causes_); }

OperatorReply ControlTick::reply_to(const OperatorRequest& request) const {
  OperatorReply r;
  r.id = request.id;
  r.verb = request.verb;
  r.hand_error = last_hand_error_;
  return r;
}

void ControlTick::reply(const OperatorReply& r) {
  if (!queues_.replies.try_push(r)) ++counters_.replies_dropped;
}

void ControlTick::cancel_turns() { counters_.steps_cancelled += static_cast<std::uint64_t>(turns_.cancel()); }

void ControlTick::track_pace(double now_s, bool turn_taken) {
  PaceInputs p;
  p.now_s = now_s;
  p.turn_taken = turn_taken;
  p.event = last_out_.event;
  p.in_grasp = core_.state() == State::grasp;
  p.targets = joint_link_.progress();
  p.frame_s = tactile_link_.has_contacts() ? tactile_link_.contacts_s() : -1.0;
  pace_.update(p);
}

void ControlTick::publish(const Inputs& in, double now_s, const LinkIo& joints, const LinkIo& tactile) {
  telemetry_ = make_telemetry(counters_.ticks, in, last_out_, turns_.steps());
  telemetry_.time_s = now_s;
  telemetry_.pad_scale = config_.pad_scale;
  telemetry_.faults = faults_;
  telemetry_.joint_link = joint_link_.phase();
  telemetry_.axes = joint_link_.axes();
  telemetry_.after_axes = after_axes_;
  telemetry_.tactile_link = tactile_link_.phase();
  telemetry_.joint_link_errno = joints.last_errno;
  telemetry_.tactile_link_errno = tactile.last_errno;
  telemetry_.joints_age_s = in.joints_age_s;
  telemetry_.tactile_age_s = in.tactile_age_s;
  telemetry_.pace = pace_.latest();
  telemetry_.joint_exchanges_per_s = exchanges_per_s_;
  if (!queues_.telemetry.try_push(telemetry_)) ++counters_.telemetry_dropped;
}

void ControlTick::record(const Inputs& in, double now_s, const LinkIo& joints, const LinkIo& tactile,
                         std::uint8_t flags, const OpposedJoints& held_targets) {
  if (!recording_) {  // frozen: the socket thread is writing the ring
    if (dump_due_) ++counters_.dumps_missed;
    return;
  }
  TickRecord r;
  r.tick = counters_.ticks;
  r.now_s = now_s;
  r.flags = flags;
  r.faults = faults_;
  r.causes = causes_;
  r.joint_link = joint_link_.phase();
  r.tactile_link = tactile_link_.phase();
  r.axes = joint_link_.axes();
  r.joints_bus_off = joints.bus_off;
  r.tactile_bus_off = tactile.bus_off;
  r.queued_steps = turns_.steps();
  r.held_targets = held_targets;
  r.in = in;
  r.out = last_out_;
  recorder_.record(r);
  if (dump_due_) recorder_.freeze(*dump_due_, dump_request_);
}

void ControlTick::want_dump(DumpCause cause) {
  // A fault outweighs a lost object, which outweighs a request: the file is named by the cause.
  if (!dump_due_ || static_cast<int>(cause) < static_cast<int>(*dump_due_)) dump_due_ = cause;
}

void ControlTick::report(double now_s) {
  LoopReport r;
  r.rate_hz = config_.loop_rate_hz;
  if (loop_stats_ != nullptr) {
    r.cycles = loop_stats_->cycles;
    r.overruns = loop_stats_->overruns;
    r.skipped_periods = loop_stats_->skipped_periods;
    r.wakeup_p50_us = loop_stats_->wakeup_latency.percentile_us(0.5);
    r.wakeup_p99_us = loop_stats_->wakeup_latency.percentile_us(0.99);
    r.wakeup_max_us = static_cast<double>(loop_stats_->wakeup_latency.max_ns()) / 1000.0;
    r.loop_p50_us = loop_stats_->loop_time.percentile_us(0.5);
    r.loop_p99_us = loop_stats_->loop_time.percentile_us(0.99);
    r.loop_max_us = static_cast<double>(loop_stats_->loop_time.max_ns()) / 1000.0;
  }
  r.telemetry_dropped = counters_.telemetry_dropped;
  r.joint_link = joint_link_.counters();
  if (now_s > last_report_s_) {
    exchanges_per_s_ = static_cast<double>(r.joint_link.exchanges - last_report_exchanges_) / (now_s - last_report_s_);
  }
  last_report_s_ = now_s;
  last_report_exchanges_ = r.joint_link.exchanges;
  r.joint_retries = joint_link_.exchange().counters().retries;
  r.joint_timeouts = joint_link_.exchange().counters().timeouts;
  r.joint_crc_refusals = joint_link_.exchange().counters().crc_refusals;
  const sdh2::ReplyCounters replies = joint_link_.exchange().parser_counters();
  r.joint_crc_errors = replies.crc_errors;
  r.joint_last_bad_crc_carried = replies.frames.last_bad_crc_carried;
  r.joint_last_bad_crc_computed = replies.frames.last_bad_crc_computed;
  r.joint_refusals_asked_again = joint_link_.exchange().counters().refusals_asked_again;
  r.joint_refusals_not_repeated = joint_link_.exchange().counters().refusals_not_repeated;
  r.joint_readings_rejected = joint_link_.reading_gate().rejected();
  if (joint_link_.reading_gate().last_rejection()) r.joint_last_rejected = *joint_link_.reading_gate().last_rejection();
  r.tactile_frames = tactile_link_.counters().frames;
  r.tactile_invalid_frames = tactile_link_.client().counters().invalid_frames;
  r.tactile_restarts = tactile_link_.counters().restarts;
  r.tactile_threshold_refusals = tactile_link_.client().counters().threshold_refusals;
  r.tactile_frames_repeated = tactile_link_.frame_gate().repeated();
  r.tactile_frames_rejected = tactile_link_.frame_gate().rejected();
  if (tactile_link_.frame_gate().last_rejection())
    r.tactile_last_rejected = *tactile_link_.frame_gate().last_rejection();
  r.last_hand_error = last_hand_error_;
  r.resumed_grasp = resumed_grasp_;
  queues_.reports.try_push(r);  // a full queue means the socket thread has not caught up: skip
}

}  // namespace sdh::daemon
