// SPDX-License-Identifier: Apache-2.0
// Cost of the core's step on its three paths, and of reducing two tactile pads to contacts.
// Run with scripts/bench; figures are reported, never asserted.
#include "texel_synthesis.hpp"

#include "sdh/core.hpp"

#include <benchmark/benchmark.h>

#include <array>

using namespace sdh;
using namespace sdh::test;

namespace {

using Pad = std::array<std::uint16_t, kDistalTexels>;

/// Readings of a symmetric grasp at about 2.5 N (in band), as texels and as joints.
struct Readings {
  Readings() {
    const FingerJoints q{deg_to_rad(-5.0), deg_to_rad(15.0)};
    in.joints = {q, q};
    for (Pad& pad : pads) {
      synthesize_pad(config.hand.distal_pad, config.tactile, ContactBlob{.along_mm = 24.0, .force_n = 2.6}, pad, &rng,
                     8.0);
    }
    reduce();
  }
  void reduce() {
    for (int i = 0; i < kFingers; ++i) in.contacts[i] = process_pad(config.hand.distal_pad, config.tactile, pads[i]);
  }
  CoreConfig config{};
  std::mt19937 rng{7};
  std::array<Pad, kFingers> pads{};
  Inputs in{};
};

/// A core brought into `state` with those readings.
Core prepared(Readings& r, State state) {
  Core core(r.config);
  r.in.command = Command::close;
  core.step(r.in);
  if (state == State::close) return core;
  r.in.time_s += 0.01, r.in.command = Command::none;
  core.step(r.in);  // grasped
  if (state == State::turn_cw) {
    r.in.time_s += 0.01, r.in.command = Command::turn_cw;
    core.step(r.in);
  }
  r.in.command = Command::none;
  return core;
}

void BM_TactileTwoPads(benchmark::State& state) {
  Readings r;
  for (auto _ : state) {
    r.reduce();
    benchmark::DoNotOptimize(r.in.contacts);
  }
}
BENCHMARK(BM_TactileTwoPads);

// The full turn: tactile reduction of both pads, then the step that plans the next contacts,
// solves both IKs and checks friction. Each iteration starts from a copy of a core waiting in
// S_turnC (the copy is a few hundred bytes and is included in the figure).
void BM_StepTurnWithTactile(benchmark::State& state) {
  Readings r;
  const Core turning = prepared(r, State::turn_cw);
  r.in.time_s += 0.01;
  for (auto _ : state) {
    Core core = turning;
    r.reduce();
    const Outputs out = core.step(r.in);
    benchmark::DoNotOptimize(out);
  }
  Core check = turning;
  if (check.step(r.in).state != State::move) state.SkipWithError("the turn was not executed");
}
BENCHMARK(BM_StepTurnWithTactile);

// Holding with the force in band: measure, friction of the current configuration, estimate.
void BM_StepHold(benchmark::State& state) {
  Readings r;
  Core core = prepared(r, State::grasp);
  for (auto _ : state) {
    r.in.time_s += 0.001;
    const Outputs out = core.step(r.in);
    benchmark::DoNotOptimize(out);
  }
  if (core.state() != State::grasp) state.SkipWithError("left the grasp");
}
BENCHMARK(BM_StepHold);

// Closing: targets advance towards the closed pose, guarded per finger.
void BM_StepClose(benchmark::State& state) {
  Readings r;
  r.in.contacts = {};
  Core core = prepared(r, State::close);
  for (auto _ : state) {
    r.in.time_s += 1e-6;  // slow enough never to reach the closed pose or the timeout
    const Outputs out = core.step(r.in);
    benchmark::DoNotOptimize(out);
  }
  if (core.state() != State::close) state.SkipWithError("left S_close");
}
BENCHMARK(BM_StepClose);

}  // namespace

BENCHMARK_MAIN();
