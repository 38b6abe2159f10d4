// SPDX-License-Identifier: Apache-2.0
#pragma once
// The body the latency benchmark's loop runs: a control tick doing the daemon's work, until the
// daemon's own tick exists to take its place. At the DSACON32m's frame rate (30 frames/s) a tick
// takes a new tactile frame: both fingertip pads' texels rendered from the quasi-static test plant
// (where the daemon would decode the frame that arrived) and reduced with process_pad. Every tick
// steps the manipulation core on the latest contacts and joints and passes its targets to the
// plant. A scripted operator closes, turns back and forth in bursts, opens, and starts again,
// so the loop goes through every path of the core: closing, turning, refusals, holding, opening.
//
// Constructing it allocates; tick() never does.

#include "quasi_static_plant.hpp"

#include "sdh/core.hpp"

#include <array>
#include <cstdint>
#include <random>

namespace sdh::bench {

struct TickCounts {
  std::uint64_t ticks = 0;
  std::uint64_t tactile_frames = 0;  ///< ticks that took a new frame of both pads
  std::uint64_t grasps = 0;          ///< Event::grasped
  std::uint64_t turns_started = 0;   ///< Event::turn_started
  std::uint64_t turns_refused = 0;   ///< Event::turn_refused
  std::uint64_t opened = 0;          ///< Event::opened
};

class GraspTurnTick {
 public:
  /// Turn presses per burst in one direction, and bursts (alternating ccw, cw) per grasp.
  static constexpr int kTurnsPerBurst = 30;
  static constexpr int kBurstsPerGrasp = 4;
  /// The DSACON32m streams frames at its highest rate, 30 per second.
  static constexpr double kTactileFrameRate_hz = 30.0;

  explicit GraspTurnTick(const CoreConfig& config = CoreConfig{});

  /// One control tick at `time_s` (monotonic, any origin, increasing).
  void tick(double time_s);

  const TickCounts& counts() const { return counts_; }

 private:
  /// Renders and reduces both pads when a frame is due; otherwise the last frame only ages.
  void take_tactile_frame(double time_s);
  /// The operator's key for this tick: one press whenever the core is ready for it.
  Command operator_key();

  CoreConfig config_;
  test::SlabObject object_;
  Core core_;
  test::QuasiStaticPlant plant_;
  std::array<std::array<std::uint16_t, kDistalTexels>, kFingers> pads_{};
  std::mt19937 rng_{1};
  Inputs in_{};
  double frame_time_s_ = 0.0;  ///< when the latest tactile frame was taken
  double next_frame_s_ = 0.0;  ///< when the next one is due
  bool have_frame_ = false;
  State last_state_ = State::init;
  int turns_pressed_ = 0;  ///< since the grasp
  TickCounts counts_{};
};

}  // namespace sdh::bench
