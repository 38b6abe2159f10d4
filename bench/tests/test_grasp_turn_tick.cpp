// SPDX-License-Identifier: Apache-2.0
// The latency benchmark's loop body does the daemon's work and allocates nothing while it does:
// counted over a long session that closes, turns both ways, is refused, and opens, repeatedly.
#include "allocation_counter.hpp"
#include "grasp_turn_tick.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Core>

#include <memory>

using namespace sdh::bench;

namespace {

void run_ticks(GraspTurnTick& tick, int from, int to, double tick_s) {
  for (int k = from; k < to; ++k) tick.tick(k * tick_s);
}

}  // namespace

TEST_CASE("the loop body goes through every path of the core and allocates nothing") {
  auto tick = std::make_unique<GraspTurnTick>();
  constexpr double kTick_s = 0.01;    // the daemon's default 100 Hz
  run_ticks(*tick, 0, 200, kTick_s);  // warm-up: first use of everything
  const TickCounts before = tick->counts();

  Eigen::internal::set_is_malloc_allowed(false);
  sdh::test::start_counting_allocations();
  run_ticks(*tick, 200, 12'200, kTick_s);
  const std::size_t allocations = sdh::test::stop_counting_allocations();
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(allocations == 0);

  const TickCounts& after = tick->counts();
  CHECK(after.ticks == 12'200);
  // 120 s of sessions: each grasp turns both ways, meets the friction limit and opens again.
  CHECK(after.tactile_frames - before.tactile_frames == 3'600);  // 30 frames/s, whatever the tick rate
  CHECK(after.grasps - before.grasps >= 3);
  CHECK(after.turns_started - before.turns_started >= 100);
  CHECK(after.turns_refused - before.turns_refused >= 10);
  CHECK(after.opened - before.opened >= 3);
}

TEST_CASE("the loop body's session does not depend on the loop rate") {
  // The operator acts on the core's state, the core on time and frames come on their own 30 Hz
  // clock, so 30 s of 1 kHz ticks go through the same session as 30 s of 100 Hz ticks, in finer
  // steps (moves settle sooner, so more turns fit, and a refused key is pressed again sooner).
  GraspTurnTick at_100_hz;
  GraspTurnTick at_1_khz;
  run_ticks(at_100_hz, 0, 3'000, 0.01);
  run_ticks(at_1_khz, 0, 30'000, 0.001);
  const TickCounts& slow = at_100_hz.counts();
  const TickCounts& fast = at_1_khz.counts();
  CHECK(slow.tactile_frames == 900);
  CHECK(fast.tactile_frames == 900);
  CHECK(slow.grasps >= 2);
  CHECK(fast.grasps >= 2);
  CHECK(slow.turns_refused >= 1);
  CHECK(fast.turns_refused >= 1);
  CHECK(fast.turns_started >= slow.turns_started * 3 / 4);
  // Finer steps also change where each grasp starts, and with it how far the turns go.
  CHECK(fast.turns_started <= slow.turns_started * 3 / 2);
}
