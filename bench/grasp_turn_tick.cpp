// SPDX-License-Identifier: Apache-2.0
#include "grasp_turn_tick.hpp"

#include "texel_synthesis.hpp"

namespace sdh::bench {

namespace {

/// The scripted session's slab (sdh-core-scenario): faces tilted so the contacts sit unevenly.
test::SlabObject tilted_slab() {
  test::SlabObject slab;
  slab.face_tilt_rad = {deg_to_rad(3.0), deg_to_rad(-2.0)};
  return slab;
}

/// A fresh object standing between the fingers in their open pose.
test::QuasiStaticPlant open_plant(const CoreConfig& config, const test::SlabObject& object) {
  return test::QuasiStaticPlant(config.hand, object, {config.params.open_pose, config.params.open_pose});
}

/// What the pads read back: measurement noise like the DSA matrices' (8 counts).
constexpr double kTexelNoiseCounts = 8.0;

}  // namespace

GraspTurnTick::GraspTurnTick(const CoreConfig& config)
    : config_(config), object_(tilted_slab()), core_(config_), plant_(open_plant(config_, object_)) {}

void GraspTurnTick::tick(double time_s) {
  in_.time_s = time_s;
  in_.joints = plant_.joints();  // the SDH2 answers a joint read every tick
  take_tactile_frame(time_s);
  in_.command = operator_key();

  const Outputs out = core_.step(in_);
  if (out.targets_changed) plant_.command(out.targets);

  counts_.grasps += out.event == Event::grasped;
  counts_.turns_started += out.event == Event::turn_started;
  counts_.turns_refused += out.event == Event::turn_refused;
  counts_.opened += out.event == Event::opened;
  // Back in S_init the object was let go or lost: a fresh one waits between the open fingers.
  if (out.state == State::init && last_state_ != State::init) {
    plant_ = open_plant(config_, object_);
    turns_pressed_ = 0;
  }
  last_state_ = out.state;
  ++counts_.ticks;
}

void GraspTurnTick::take_tactile_frame(double time_s) {
  constexpr double kFramePeriod_s = 1.0 / kTactileFrameRate_hz;
  if (have_frame_ && time_s < next_frame_s_) {
    in_.tactile_age_s = time_s - frame_time_s_;
    return;
  }
  // Frames come on the controller's own clock: the next one a period after the last was due, or
  // a period from now after a gap.
  next_frame_s_ =
      have_frame_ && time_s - next_frame_s_ < kFramePeriod_s ? next_frame_s_ + kFramePeriod_s : time_s + kFramePeriod_s;
  const std::array<Contact, kFingers> truth = plant_.contacts();
  for (int i = 0; i < kFingers; ++i) {
    const test::ContactBlob blob{.along_mm = truth[i].along_mm, .force_n = truth[i].present ? truth[i].force_n : 0.0};
    test::synthesize_pad(config_.hand.distal_pad, config_.tactile, blob, pads_[i], &rng_, kTexelNoiseCounts);
    in_.contacts[i] = process_pad(config_.hand.distal_pad, config_.tactile, pads_[i]);
  }
  frame_time_s_ = time_s;
  have_frame_ = true;
  in_.tactile_age_s = 0.0;
  ++counts_.tactile_frames;
}

Command GraspTurnTick::operator_key() {
  // The first tick only gives the core its readings; afterwards a key whenever the core waits
  // for one, as the daemon passes on the next queued command.
  if (counts_.ticks == 0) return Command::none;
  if (last_state_ == State::init) return Command::close;
  if (last_state_ != State::grasp) return Command::none;
  if (turns_pressed_ == kTurnsPerBurst * kBurstsPerGrasp) return Command::open;
  const bool counter_clockwise = (turns_pressed_++ / kTurnsPerBurst) % 2 == 0;
  return counter_clockwise ? Command::turn_ccw : Command::turn_cw;
}

}  // namespace sdh::bench
