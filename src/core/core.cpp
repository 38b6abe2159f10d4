// SPDX-License-Identifier: Apache-2.0
#include "sdh/core.hpp"

#include "sdh/contact_geometry.hpp"
#include "sdh/strategy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sdh {

namespace {

/// Frames the slip watch judges at a grip loosened for a turn before the turn goes ahead: 0.2 s
/// at the pads' 30 frames a second, after the reference's.
constexpr int kLoosenedFramesJudged = 6;
/// Two tactile frames agree that the contacts are still when neither moved more than this along its
/// pad between them: four times the emulator's noise at rest (0.05 mm), less than half of what a
/// step of 0.25° rolls a contact on a flat side (some 0.5 mm).
constexpr double kStillContactMm = 0.2;

bool finite(const OpposedJoints& q) {
  for (const FingerJoints& f : q) {
    if (!std::isfinite(f.proximal_rad) || !std::isfinite(f.distal_rad)) return false;
  }
  return true;
}

bool finite(const Contact& c) {
  return std::isfinite(c.force_n) && std::isfinite(c.along_mm) && std::isfinite(c.across_mm);
}

double max_joint_difference(const OpposedJoints& a, const OpposedJoints& b) {
  double d = 0.0;
  for (int i = 0; i < kFingers; ++i) {
    d = std::max({d, std::abs(a[i].proximal_rad - b[i].proximal_rad), std::abs(a[i].distal_rad - b[i].distal_rad)});
  }
  return d;
}

double max_joint_difference(const FingerJoints& a, const FingerJoints& b) {
  return std::max(std::abs(a.proximal_rad - b.proximal_rad), std::abs(a.distal_rad - b.distal_rad));
}

/// Moves `from` towards `to` in joint space by at most `step_rad` on the joint that has
/// farthest to go, the other joint in proportion, so both arrive together.
FingerJoints approach(const FingerJoints& from, const FingerJoints& to, double step_rad) {
  const double remaining = max_joint_difference(from, to);
  if (remaining <= step_rad) return to;
  const double f = step_rad / remaining;
  return {from.proximal_rad + f * (to.proximal_rad - from.proximal_rad),
          from.distal_rad + f * (to.distal_rad - from.distal_rad)};
}

/// How far the middle of a finger's pad is ahead of where it is, at the pose of its targets.
double pad_lead_mm(const HandGeometry& hand, const FingerPose& target, const FingerPose& measured) {
  const Vec2 pad_middle = pad_point(hand.tip_pad, 0.5 * hand.tip_pad.surface_length_mm()).position_mm;
  return (tip_point_to_world(target, pad_middle) - tip_point_to_world(measured, pad_middle)).norm();
}

Refusal refusal_for(IkStatus status) {
  return status == IkStatus::joint_limit ? Refusal::joint_limit : Refusal::unreachable;
}

/// Contact points and normals of both fingertips at poses `pose` and pad points `pad`.
struct ContactFrame {
  std::array<Vec2, kFingers> point;
  std::array<Vec2, kFingers> normal;
};

ContactFrame contact_frame(const OpposedPoses& pose, const std::array<PadPoint, kFingers>& pad) {
  ContactFrame frame;
  for (int i = 0; i < kFingers; ++i) {
    frame.point[i] = tip_point_to_world(pose[i], pad[i].position_mm);
    frame.normal[i] = tip_direction_to_world(pose[i], pad[i].normal);
  }
  return frame;
}

}  // namespace

struct Core::Measurement {
  OpposedPoses pose{};                         ///< the fingertips at the measured joints (NaN when they are not finite)
  bool fresh = false;                          ///< readings recent and finite
  bool both = false;                           ///< fresh and both pads in contact
  std::array<double, kFingers> pad_force_n{};  ///< 0 for a pad without contact
  std::array<PadPoint, kFingers> pad{};
  std::array<VirtualLink, kFingers> link{};
  ContactFrame contact{};
  double force_n = 0.0;
  double distance_mm = 0.0;
};

Core::Core(const CoreConfig& config)
    : config_(config), target_poses_(forward_poses(config.hand, targets_)), slip_detector_(config.params.slip) {}

ForceBand Core::unraised_band() const {
  const ManipulationParams& p = config_.params;
  ForceBand b = p.force_band;
  if (p.carry_force_n > b.min_n) {
    b.min_n = p.carry_force_n;
    b.max_n = p.max_grip_force_n;
  }
  return b;
}

ForceBand Core::band() const {
  ForceBand b = unraised_band();
  b.min_n += grip_raise_n_;
  b.max_n = std::min(b.max_n + grip_raise_n_, config_.params.max_grip_force_n);
  return b;
}

double Core::pad_edge_room_mm(double along_mm) const {
  const ManipulationParams& p = config_.params;
  const double length = config_.hand.tip_pad.surface_length_mm();
  return std::min(along_mm - p.pad_joint_margin_mm, length - p.pad_tip_margin_mm - along_mm);
}

bool Core::near_side_edge(double along_mm, double across_mm) const {
  // The distal pad is narrower in its rows at the tip end (the controller's mask).
  const PadLayout& pad = config_.hand.distal_pad;
  const double narrow_from_mm = config_.hand.tip_pad.surface_length_mm() - pad.narrow_rows * pad.pitch_mm;
  const int cols = along_mm > narrow_from_mm ? pad.narrow_cols : pad.cols;
  return std::abs(across_mm) > 0.5 * cols * pad.pitch_mm - pad.pitch_mm;
}

Core::Measurement Core::measure(const Inputs& in) const {
  Measurement m;
  m.pose = forward_poses(config_.hand, in.joints);
  const double max_age = config_.params.max_input_age_s;
  m.fresh = finite(in.joints) && finite(in.contacts[0]) && finite(in.contacts[1]) && in.joints_age_s >= 0.0 &&
            in.joints_age_s <= max_age && in.tactile_age_s >= 0.0 && in.tactile_age_s <= max_age;
  if (!m.fresh) return m;
  for (int i = 0; i < kFingers; ++i) {
    const Contact& c = in.contacts[i];
    m.pad_force_n[i] = c.present ? c.force_n : 0.0;
    m.pad[i] = pad_point(config_.hand.tip_pad, c.along_mm);
    m.link[i] = virtual_link(m.pad[i].position_mm);
  }
  m.both = in.contacts[0].present && in.contacts[1].present;
  if (!m.both) return m;
  m.contact = contact_frame(m.pose, m.pad);
  m.force_n = grasp_force(m.pad_force_n[0], m.pad_force_n[1]);
  m.distance_mm = (m.contact.point[1] - m.contact.point[0]).norm();
  return m;
}

Outputs Core::step(const Inputs& in) {
  if (!have_targets_ && finite(in.joints)) {
    assign_targets(in.joints);  // start by holding still wherever the hand is
    have_targets_ = true;
  }
  // Time that runs backwards or jumps is a caller's bug; it must not make the core leap.
  if (!have_time_) {
    last_time_s_ = in.time_s;
    state_entered_s_ = in.time_s;
    have_time_ = true;
  }

  const Measurement m = measure(in);
  Outputs out;
  out.command = in.command;
  out.inputs_fresh = m.fresh;
  out.both_contacts = m.both;
  for (int i = 0; i < kFingers; ++i) out.contact_along_mm[i] = in.contacts[i].present ? in.contacts[i].along_mm : 0.0;
  if (m.both) {
    out.contact_points_mm = m.contact.point;
    out.grasp_force_n = m.force_n;
    out.contact_distance_mm = m.distance_mm;
    out.force_signal = m.force_n > config_.params.desired_force_n;
    out.current_friction = check_friction(m.contact.point, m.contact.normal, config_.params.friction_coefficient);
  }
  if (grasp_established_ && m.fresh) {
    const std::array<Vec2, kFingers> pads{m.pad[0].position_mm, m.pad[1].position_mm};
    if (m.both) {
      orientation_.update(m.pose, pads);
      orientation_rad_ = orientation_.orientation_rad();
      contact_segment_rad_ = orientation_.contact_segment_rad();
    } else {
      orientation_.skip(m.pose);
    }
  }

  if (in.targets_pending) await_targets(in);
  const SlipReport slip = watch_for_slip(in, m);
  if (slip.detected()) react_to_slip(in, slip, 0.0, out);
  if (!handle_command(in, out)) {
    switch (state_) {
      case State::init: break;
      case State::close: run_close(in, m, out); break;
      case State::open: run_open(in, out); break;
      case State::grasp: run_grasp(in, m, out); break;
      case State::turn_cw: run_turn(in, m, -config_.params.turn_step_rad, out); break;
      case State::turn_ccw: run_turn(in, m, +config_.params.turn_step_rad, out); break;
      case State::move: run_move(in, m, out); break;
    }
  }

  // A slip is the step's event unless the step did something weightier (lost, refused, ...).
  if (out.slip.detected() && (out.event == Event::none || out.event == Event::force_adjusted)) out.event = Event::slip;
  last_time_s_ = std::max(last_time_s_, in.time_s);
  out.grip_raise_n = grip_raise_n_;
  const ForceBand held_band = band();
  out.force_band_n = {held_band.min_n, held_band.max_n};
  out.orientation_uncertainty_rad = uncertainty_rad_;
  out.orientation_trusted = uncertainty_rad_ <= config_.params.trusted_uncertainty_rad;
  out.state = state_;
  out.targets = targets_;
  out.grasp_established = grasp_established_;
  out.orientation_rad = orientation_rad_;
  out.contact_segment_rad = contact_segment_rad_;
  out.squeeze_mm = squeeze_mm_;
  return out;
}

bool Core::resume_grasp(const Inputs& in, const OpposedJoints& held_targets) {
  if (state_ != State::init || grasp_established_ || !finite(held_targets)) return false;
  const Measurement m = measure(in);
  if (!m.both || m.force_n < config_.params.lost_force_n) return false;
  assign_targets(held_targets);
  have_targets_ = true;
  last_time_s_ = in.time_s;
  have_time_ = true;
  enter_grasp(in, m);
  return true;
}

bool Core::handle_command(const Inputs& in, Outputs& out) {
  const bool holding =
      state_ == State::grasp || state_ == State::turn_cw || state_ == State::turn_ccw || state_ == State::move;
  switch (in.command) {
    case Command::none: return false;
    case Command::open:
      if (state_ == State::open) {
        out.refusal = Refusal::already_opening;
        return false;
      }
      enter_open(in, out);
      return true;
    case Command::close:
      if (state_ == State::init || state_ == State::open) {
        // Close from wherever the fingers are now, not from where an earlier target was.
        if (finite(in.joints)) assign_targets(in.joints);
        enter(State::close, in);
        return true;
      }
      out.refusal = state_ == State::close   ? Refusal::already_closing
                    : state_ == State::grasp ? Refusal::already_grasped
                                             : Refusal::busy;
      return false;
    case Command::turn_cw:
    case Command::turn_ccw:
      if (!holding) {
        out.refusal = Refusal::not_grasped;
        return false;
      }
      if (state_ != State::grasp) {
        out.refusal = Refusal::busy;
        return false;
      }
      enter(in.command == Command::turn_cw ? State::turn_cw : State::turn_ccw, in);
      return true;
  }
  return false;
}

void Core::enter(State next, const Inputs& in) {
  state_ = next;
  state_entered_s_ = in.time_s;
  settle_reference_ = in.joints;
  settle_since_s_ = in.time_s;
  have_still_reference_ = false;
  lost_suspected_ = false;
}

void Core::enter_open(const Inputs& in, Outputs& out) {
  grasp_established_ = false;
  squeeze_mm_ = 0.0;
  set_targets({config_.params.open_pose, config_.params.open_pose}, out);
  enter(State::open, in);
}

void Core::enter_grasp(const Inputs& in, const Measurement& m) {
  orientation_.reset(m.pose, {m.pad[0].position_mm, m.pad[1].position_mm});
  grasp_established_ = true;
  orientation_rad_ = 0.0;
  contact_segment_rad_ = 0.0;
  rolling_mm_per_step_ = {};
  have_rolling_ = false;
  grip_raise_n_ = 0.0;
  squeeze_now_ = false;
  slip_quiet_until_s_ = -1e300;
  loosened_for_turn_ = false;
  uncertainty_rad_ = 0.0;
  slip_detector_.reset();
  // The closing targets already press into the object; carry that squeeze over so the
  // first force regulation continues from it instead of releasing the grasp.
  const ContactFrame commanded = contact_frame(target_poses_, m.pad);
  const double commanded_distance = (commanded.point[1] - commanded.point[0]).norm();
  squeeze_mm_ = std::clamp(m.distance_mm - commanded_distance, 0.0, config_.params.max_squeeze_mm);
  last_regulation_s_ = in.time_s;
  tactile_current_from_s_ = in.time_s;
  enter(State::grasp, in);
}

void Core::set_targets(const OpposedJoints& targets, Outputs& out) {
  if (max_joint_difference(targets, targets_) > 0.0) out.targets_changed = true;
  assign_targets(targets);
}

void Core::assign_targets(const OpposedJoints& targets) {
  targets_ = targets;
  target_poses_ = forward_poses(config_.hand, targets_);
}

void Core::run_close(const Inputs& in, const Measurement& m, Outputs& out) {
  const ManipulationParams& p = config_.params;
  // The paper's S_F (the mean force above F_d) alone can hold while one pad barely touches: the
  // object, still held by whoever hands it over, presses on one finger only. Let go then, it
  // turns between the pads (7° on the emulator) after the orientation's reference was taken.
  // So each pad must also feel more than F_min: a pinch on both sides.
  const bool both_pressed = std::min(m.pad_force_n[0], m.pad_force_n[1]) > p.force_band.min_n;
  if (m.both && m.force_n > p.desired_force_n && both_pressed) {
    enter_grasp(in, m);
    out.event = Event::grasped;
    return;
  }
  if (in.time_s - state_entered_s_ >= p.close_timeout_s) {
    out.event = Event::close_timeout;
    enter_open(in, out);
    return;
  }
  if (!m.fresh) return;  // cannot tell whether a pad touches: hold

  bool at_closed_pose = true;
  OpposedJoints next = targets_;
  const double step_rad = p.close_speed_rad_s * std::clamp(in.time_s - last_time_s_, 0.0, 0.1);
  for (int i = 0; i < kFingers; ++i) {
    // Each finger stops advancing once its own pad feels F_d (a guarded move), so the object is
    // not shoved across by the finger that touched first.
    // A finger's targets advance only while its pad is less than close_lead_mm ahead of where it
    // is measured: when the tactile frame that shows the touch comes late, the finger has stopped
    // at the object and its targets with it, so the servo presses with a bounded force instead of
    // one that grows with the delay. They never go back: the measured angles lag a moving finger.
    const bool may_advance = pad_lead_mm(config_.hand, target_poses_[i], m.pose[i]) < p.close_lead_mm;
    if (m.pad_force_n[i] <= p.desired_force_n && may_advance) next[i] = approach(targets_[i], p.closed_pose, step_rad);
    at_closed_pose = at_closed_pose && max_joint_difference(next[i], p.closed_pose) == 0.0 &&
                     max_joint_difference(in.joints[i], p.closed_pose) <= p.pose_tolerance_rad;
  }
  set_targets(next, out);
  if (at_closed_pose) {
    out.event = Event::nothing_grasped;
    enter_open(in, out);
  }
}

void Core::run_open(const Inputs& in, Outputs& out) {
  const ManipulationParams& p = config_.params;
  const bool at_open_pose = finite(in.joints) && in.joints_age_s <= p.max_input_age_s &&
                            max_joint_difference(in.joints[0], p.open_pose) <= p.pose_tolerance_rad &&
                            max_joint_difference(in.joints[1], p.open_pose) <= p.pose_tolerance_rad;
  if (at_open_pose) {
    out.event = Event::opened;
    enter(State::init, in);
  } else if (in.time_s - state_entered_s_ >= p.move_timeout_s) {
    out.event = Event::move_timeout;
    enter(State::init, in);
  }
}

bool Core::object_lost(const Inputs& in, const Measurement& m) {
  if (!m.fresh) return false;  // no evidence either way
  const bool looks_lost = !m.both || m.force_n < config_.params.lost_force_n;
  if (!looks_lost) {
    lost_suspected_ = false;
    return false;
  }
  if (!lost_suspected_) {
    lost_suspected_ = true;
    lost_since_s_ = in.time_s;
  }
  return in.time_s - lost_since_s_ >= config_.params.lost_after_s;
}

void Core::lose_object(const Inputs& in, Outputs& out) {
  out.event = Event::object_lost;
  grasp_established_ = false;
  squeeze_mm_ = 0.0;
  set_targets(in.joints, out);  // hold still where the fingers are; never open on our own
  enter(State::init, in);
}

void Core::run_grasp(const Inputs& in, const Measurement& m, Outputs& out) {
  if (object_lost(in, m)) return lose_object(in, out);
  if (regulate_force(in, m, out)) out.event = Event::force_adjusted;
}

bool Core::regulate_force(const Inputs& in, const Measurement& m, Outputs& out, bool at_once) {
  const ManipulationParams& p = config_.params;
  if (!m.both || (!squeeze_now_ && !at_once && in.time_s - last_regulation_s_ < p.regulation_interval_s)) return false;
  // Only a tactile frame taken after the last adjustment had time to act shows its effect: acting
  // on an older one again and again (frames lost for a while) opened the grasp step after step.
  if (in.time_s - in.tactile_age_s < tactile_current_from_s_) return false;
  // A slip squeezes by λ at once, as far as F_max allows: the grip it slipped in was too weak,
  // whatever the band said of it.
  const ForceBand b = band();
  double change = squeeze_now_ && m.force_n < b.max_n ? -b.step_mm : distance_change(b, m.force_n);
  squeeze_now_ = false;
  // Squeezing a grasp whose contacts lie outside the friction cone pushes the object out between
  // the pads, as a pinched seed is: there the grip is only ever released.
  if (change < 0.0 && !check_friction(m.contact.point, m.contact.normal, p.friction_coefficient).holds) change = 0.0;
  const double squeeze = std::clamp(squeeze_mm_ - change, 0.0, p.max_squeeze_mm);
  if (squeeze == squeeze_mm_) return false;
  const ContactFrame commanded = contact_frame(target_poses_, m.pad);
  const auto points = next_contact_points(commanded.point[0], commanded.point[1], m.distance_mm - squeeze, 0.0);
  OpposedJoints next{};
  for (int i = 0; i < kFingers; ++i) {
    const IkSolution ik = inverse_contact(config_.hand, i, points[i], m.link[i]);
    if (ik.status != IkStatus::ok) return false;  // cannot press harder here; the lost check guards
    next[i] = ik.joints;
  }
  squeeze_mm_ = squeeze;
  last_regulation_s_ = in.time_s;
  tactile_current_from_s_ = in.time_s + p.settle_time_s;
  // How far a step rolls the contacts depends on how hard the pads press: the next step's rolling
  // is not compared with one made at another grip.
  have_rolling_ = false;
  set_targets(next, out);
  return true;
}

void Core::run_turn(const Inputs& in, const Measurement& m, double turn_rad, Outputs& out) {
  const ManipulationParams& p = config_.params;
  const auto refuse = [&](Refusal why) {
    out.refusal = why;
    out.event = Event::turn_refused;
    loosened_for_turn_ = false;
    enter(State::grasp, in);
    // An operator pushing on at a limit keeps the core refusing; the force is still kept in band.
    regulate_force(in, m, out);
  };
  if (!m.fresh) return refuse(Refusal::stale_input);
  // After a slip, turns wait until the grip has been still for slip_quiet_s.
  const double sense = turn_rad > 0.0 ? 1.0 : -1.0;
  if (p.enforce_slip_handling && in.time_s < slip_quiet_until_s_ && (slip_sense_ == 0.0 || slip_sense_ == sense))
    return refuse(Refusal::slip);
  // The turn waits for a tactile frame taken since the last move or force adjustment ended: an
  // older one shows neither the contacts nor the force as they are, and its force acted on turn
  // after turn (frames late on a lossy link) opened the grasp a λ per press until it dropped.
  // Frames come 30 times a second; none for max_input_age_s refuses the turn as stale above.
  if (in.time_s - in.tactile_age_s < tactile_current_from_s_) return;
  if (!m.both) return refuse(Refusal::no_contact);
  // A grip above the band is loosened before the turn, not by it: with the fingers still, the slip
  // watch sees whether the object stays (nobody watches while they turn, and a heavy object loosened
  // in a step slid away). The watch starts afresh at the loosened grip, whose contacts sit a little
  // elsewhere on the pads, and the turn waits until it has judged kLoosenedFramesJudged frames.
  const ForceBand b = band();
  if (m.force_n >= b.max_n && regulate_force(in, m, out, true)) {
    out.event = Event::force_adjusted;
    loosened_for_turn_ = true;
    slip_detector_.reset();
    return;
  }
  if (loosened_for_turn_ && slip_detector_.frames_judged() < kLoosenedFramesJudged) return;
  loosened_for_turn_ = false;
  for (int i = 0; i < kFingers; ++i) {
    if (p.enforce_pad_edge && near_side_edge(in.contacts[i].along_mm, in.contacts[i].across_mm))
      return refuse(Refusal::pad_edge);
  }

  // A step only ever squeezes (a grip above the band was loosened above).
  const double squeeze = std::clamp(squeeze_mm_ - std::min(0.0, distance_change(b, m.force_n)), 0.0, p.max_squeeze_mm);
  const double next_distance = m.distance_mm - squeeze;
  if (next_distance <= 0.0) return refuse(Refusal::unreachable);
  const ContactFrame commanded = contact_frame(target_poses_, m.pad);
  const auto points = next_contact_points(commanded.point[0], commanded.point[1], next_distance, turn_rad);

  OpposedJoints next{};
  for (int i = 0; i < kFingers; ++i) {
    const IkSolution ik = inverse_contact(config_.hand, i, points[i], m.link[i]);
    if (ik.status != IkStatus::ok) return refuse(refusal_for(ik.status));
    next[i] = ik.joints;
  }
  // S_G is judged where the fingers and the contacts will be, not where the targets are: pressed
  // on the object, the fingers stay off their targets by the same deflection, so they move by the
  // targets' change; and each contact rolls along its pad as much as it did in the last step
  // (a two-joint finger cannot keep its tip's orientation, so the pads roll on the object, by an
  // amount that depends on the object's unknown curvature; the last step measured it).
  ContactFrame planned;
  for (int i = 0; i < kFingers; ++i) {
    const FingerJoints reached{in.joints[i].proximal_rad + next[i].proximal_rad - targets_[i].proximal_rad,
                               in.joints[i].distal_rad + next[i].distal_rad - targets_[i].distal_rad};
    const FingerPose then = forward_pose(config_.hand, i, reached);
    const double along = in.contacts[i].along_mm + sense * rolling_mm_per_step_[i];
    // The pads' extent bounds a turn as much as friction does: on a round object the segment
    // always passes through the centre, so the cone check alone never stops the contact rolling off.
    // A step that would leave a contact within a margin of its pad's end is refused, unless it
    // takes the contact away from that end (the way back from the limit); one that is expected
    // not to move a contact already there is refused too (a contact on the pad's very end).
    const double room_mm = pad_edge_room_mm(along);
    if (p.enforce_pad_edge && room_mm < 0.0 && room_mm <= pad_edge_room_mm(in.contacts[i].along_mm))
      return refuse(Refusal::pad_edge);
    const PadPoint rolled =
        pad_point(config_.hand.tip_pad, std::clamp(along, 0.0, config_.hand.tip_pad.surface_length_mm()));
    planned.point[i] = tip_point_to_world(then, rolled.position_mm);
    planned.normal[i] = tip_direction_to_world(then, rolled.normal);
  }
  out.planned_friction = check_friction(planned.point, planned.normal, p.friction_coefficient);
  if (p.enforce_friction_check && !out.planned_friction->holds) {
    // Held at the cone's edge, with the operator pushing on, the object creeps as the force is
    // regulated: on the emulator's wide draw a press refused here moved it unseen by some 3/4 of
    // what an executed step's slip moved it.
    uncertainty_rad_ += p.uncertainty_per_friction_refusal * std::abs(turn_rad);
    return refuse(Refusal::friction);
  }

  step_squeezed_ = squeeze != squeeze_mm_;
  squeeze_mm_ = squeeze;
  set_targets(next, out);
  out.event = Event::turn_started;
  // Steps slip more the nearer the cone's edge they are planned (fitted on the emulator's wide
  // draw: tools/robustness/fit-uncertainty, README "Robustness on the emulator").
  const FrictionCheck& cone = *out.planned_friction;
  const double cone_use = std::max(cone.normal_angle_rad[0], cone.normal_angle_rad[1]) / cone.cone_half_angle_rad;
  uncertainty_rad_ += (p.uncertainty_per_turn + p.uncertainty_per_turn_at_cone_edge * cone_use) * std::abs(turn_rad);
  turn_sense_ = sense;
  for (int i = 0; i < kFingers; ++i) along_at_turn_mm_[i] = in.contacts[i].along_mm;
  enter(State::move, in);
}

void Core::await_targets(const Inputs& in) {
  // Time runs from when the hand has the targets. A move timed from when they were computed
  // ended before the hand began it (the link held them back until its last move was over), and
  // the next step was then planned from fingers still on their way.
  settle_reference_ = in.joints;
  settle_since_s_ = in.time_s;
  have_still_reference_ = false;
  tactile_current_from_s_ = std::max(tactile_current_from_s_, in.time_s + config_.params.settle_time_s);
}

bool Core::settled(const Inputs& in) {
  if (!finite(in.joints) || in.joints_age_s > config_.params.max_input_age_s) return false;
  if (max_joint_difference(in.joints, settle_reference_) > config_.params.settle_tolerance_rad) {
    settle_reference_ = in.joints;
    settle_since_s_ = in.time_s;
    return false;
  }
  return in.time_s - settle_since_s_ >= config_.params.settle_time_s;
}

bool Core::move_ended(const Inputs& in) {
  const ManipulationParams& p = config_.params;
  if (in.targets_pending || !std::isfinite(in.move_ends_in_s) || !finite(in.joints) || in.joints_age_s < 0.0 ||
      in.joints_age_s > p.max_input_age_s) {
    return false;
  }
  // Only readings taken after the hand's move ended count: one taken before may show fingers that
  // stand still between the ramp's samples, or before the move began.
  const double reading_s = in.time_s - in.joints_age_s;
  if (reading_s < in.time_s + in.move_ends_in_s) return false;
  // A finger pressed on the object may still give after its ramp: the fingers are still once two
  // readings agree, and frames taken since the first of them show the contacts where the move
  // left them (the rolling is measured on them, and the next step planned from them).
  if (!have_still_reference_ || max_joint_difference(in.joints, still_reference_) > p.settle_tolerance_rad) {
    still_reference_ = in.joints;
    still_since_s_ = reading_s;
    have_still_reference_ = true;
    have_still_frame_ = false;
    return false;
  }
  const double frame_s = in.time_s - in.tactile_age_s;
  if (reading_s <= still_since_s_ || frame_s < still_since_s_) return false;
  // The object may roll on under fingers already still (a heavy one settling into the grasp): ended
  // on the first frame, the next step was planned from contacts on their way, and nearly twice as
  // many presses turned the object otherwise than estimated. So two frames must agree.
  const auto contacts_near = [&] {
    for (int i = 0; i < kFingers; ++i) {
      if (!in.contacts[i].present || std::abs(in.contacts[i].along_mm - still_along_mm_[i]) > kStillContactMm)
        return false;
    }
    return true;
  };
  if (have_still_frame_ && frame_s > still_frame_s_ && contacts_near()) return true;
  if (!have_still_frame_ || frame_s > still_frame_s_) {
    for (int i = 0; i < kFingers; ++i) still_along_mm_[i] = in.contacts[i].along_mm;
    still_frame_s_ = frame_s;
    have_still_frame_ = true;
  }
  return false;
}

void Core::run_move(const Inputs& in, const Measurement& m, Outputs& out) {
  if (object_lost(in, m)) return lose_object(in, out);
  // The hand's own account of its move ends it as soon as the frames show its effect; the settle
  // window remains for callers without one, and bounds a move whose readings never agree.
  const bool ended = move_ended(in);
  const bool still = settled(in);
  if (ended || still) {
    // Frames taken from here on show the grasp as the move left it.
    const double current_from_s = ended ? still_since_s_ : in.time_s;
    out.event = Event::move_done;
    // The rolling is measured on a frame taken once the fingers were still; an older one keeps
    // the last step's estimate.
    // A step that also squeezed moved the contacts by pressing harder as well: its rolling is
    // neither judged nor kept.
    if (step_squeezed_) {
      have_rolling_ = false;
    } else if (m.both && in.time_s - in.tactile_age_s >= (ended ? still_since_s_ : settle_since_s_)) {
      std::array<double, kFingers> rolled{};
      for (int i = 0; i < kFingers; ++i) rolled[i] = turn_sense_ * (in.contacts[i].along_mm - along_at_turn_mm_[i]);
      // A non-slipping object rolls on the pads from one step to the next much as it did in the
      // last: its curvature under the pads changes slowly.
      if (have_rolling_) {
        const SlipReport slip =
            slip_detector_.check_rolling(rolled, rolling_mm_per_step_, in.time_s - state_entered_s_);
        if (slip.detected()) react_to_slip(in, slip, turn_sense_, out);
      }
      rolling_mm_per_step_ = rolled;
      have_rolling_ = true;
    }
    last_regulation_s_ = in.time_s;
    tactile_current_from_s_ = current_from_s;
    enter(State::grasp, in);
  } else if (in.time_s - state_entered_s_ >= config_.params.move_timeout_s) {
    out.event = Event::move_timeout;
    last_regulation_s_ = in.time_s;
    tactile_current_from_s_ = in.time_s;
    enter(State::grasp, in);
  }
}

SlipReport Core::watch_for_slip(const Inputs& in, const Measurement& m) {
  if (!grasp_established_ || !m.both) {
    slip_detector_.reset();
    return {};
  }
  const double frame_s = in.time_s - in.tactile_age_s;
  if (frame_s <= last_frame_s_) return {};  // the detector has seen this frame
  last_frame_s_ = frame_s;
  // The contacts are watched while the object is held and no turn moves the fingers (a turn that
  // waits has not moved them yet); a turn step rolls them, and so the watch starts afresh after
  // one. Idle force adjustments keep it: they move the fingers along the segment, which hardly
  // moves the contacts on the pads, and an object let go of by a releasing grip (an overshoot
  // released) slides just then. Their frames are skipped
  // until they show the adjustment's effect. (A grip loosened for a waiting turn starts it afresh:
  // see run_turn.) Joints that moved more than a force adjustment can move them start it afresh too.
  const bool joints_near = max_joint_difference(in.joints, slip_joints_) <= config_.params.slip.rest_joint_rad;
  const bool held_still = state_ == State::grasp || state_ == State::turn_cw || state_ == State::turn_ccw;
  if (!held_still || !joints_near) {
    slip_joints_ = in.joints;
    slip_detector_.reset();
    return {};
  }
  if (in.targets_pending || frame_s < tactile_current_from_s_) return {};
  return slip_detector_.observe(frame_s, in.contacts);
}

void Core::react_to_slip(const Inputs& in, const SlipReport& slip, double sense, Outputs& out) {
  const ManipulationParams& p = config_.params;
  out.slip = slip;
  uncertainty_rad_ += p.uncertainty_per_slip_mm_rad * slip.distance_mm;
  if (!p.enforce_slip_handling) return;
  // F_min rises until it is half the configured band's width below max_grip_force_n: a band of no
  // width would squeeze and release by turns.
  const double width = p.force_band.max_n - p.force_band.min_n;
  const double headroom = p.max_grip_force_n - 0.5 * width - unraised_band().min_n;
  grip_raise_n_ = std::clamp(grip_raise_n_ + p.grip_step_n, 0.0, std::max(0.0, headroom));
  squeeze_now_ = true;
  // A slip at rest refuses both senses; one seen after a step refuses that step's sense, unless
  // turns already wait for a slip in the other.
  const bool quiet = in.time_s < slip_quiet_until_s_;
  slip_sense_ = quiet && slip_sense_ != sense ? 0.0 : sense;
  slip_quiet_until_s_ = in.time_s + p.slip_quiet_s;
}

}  // namespace sdh
