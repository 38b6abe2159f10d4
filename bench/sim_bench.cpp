// SPDX-License-Identifier: Apache-2.0
// The lockstep emulator's speed: simulated seconds per second of CPU, holding a grasp (the
// contact-heavy case). The aim is at least 20× real time on one core.
#include "sim_rig.hpp"

#include <benchmark/benchmark.h>

using namespace sdh;
using namespace sdh::sim;
using namespace sdh::sim::test;

namespace {

void BM_SimulatorHoldingGrasp(benchmark::State& state) {
  const Scenario s = shipped("wood_block");
  Simulator sim(s);
  sim.set_targets(flat_pinch(HandGeometry{}, s.object, 0.8));
  sim.start_move();
  run(sim, 1.0);  // grasped and settled
  constexpr double kStepS = 0.01;
  for (auto _ : state) sim.step(kStepS);
  if (sim.truth().dropped) state.SkipWithError("the object fell");
  // Simulated seconds per second: the real-time factor.
  state.counters["real_time_factor"] =
      benchmark::Counter(kStepS * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimulatorHoldingGrasp)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
