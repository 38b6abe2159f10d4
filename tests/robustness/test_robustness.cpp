// SPDX-License-Identifier: Apache-2.0
// The robustness figures' CI share: fixed sets of the seeded randomized episodes (scripts/robustness
// runs thousands), judged by the emulator's ground truth. On the v1 draw, the set every grasped
// object of which stays held whatever the operator presses; on the wide draw, held episodes of its
// new families and heavy objects; and the control experiment, which turns the protections off
// (the friction check, the pad-edge bound, slip handling): then objects drop from the same draw.
#include "episode.hpp"

#include <catch2/catch.hpp>

#include <cstdint>

using namespace sdh;
using namespace sdh::robustness;

TEST_CASE("seeded randomized episodes: every grasped object held to the end, the limits are reached") {
  constexpr std::uint64_t kSeed = 11;
  constexpr int kEpisodes = 24;
  int grasped = 0;
  int turns = 0;
  int friction_refusals = 0;
  for (int i = 0; i < kEpisodes; ++i) {
    const EpisodePlan plan = plan_episode(kSeed, i, Draw::v1);
    INFO("episode " << i << ": " << describe(plan));
    const EpisodeResult r = run_episode(plan);
    // The hand-over can fail before the controller holds anything; the figures count it apart.
    if (r.ending == Ending::dropped_closing) continue;
    ++grasped;
    CHECK(r.ending == Ending::completed);
    CHECK(r.presses_made == static_cast<int>(plan.presses.size()));
    turns += r.turns_executed;
    friction_refusals += r.refusals[static_cast<std::size_t>(Refusal::friction)];
  }
  // Nearly every hand-over must end in a grasp (24 of the 24 when this was written): a close that
  // drops objects is a regression, even if it never drops one it holds.
  CHECK(grasped >= kEpisodes - 2);
  // The sessions turned the objects and pushed on where the check refused: not a set of objects
  // the fingers could not move.
  CHECK(turns > 1000);
  CHECK(friction_refusals > 100);
}

TEST_CASE("wide draw: the new families and heavy objects near mu 0.4 are held to the end") {
  // Episodes of seed 7 of the wide draw, one or more of each new family and the heavy ones of low
  // friction among its first 150 that the controller holds: polygon 223 g; wedge; tall bar;
  // D-profiles; a box of 154 g at mu 0.47; a wedge of 242 g at mu 0.44; a cylinder of 185 g at mu
  // 0.45. Chosen among the held, so a guard against regressions, not a fall rate: the draw has
  // episodes that fall (README, "Robustness on the emulator").
  constexpr std::uint64_t kSeed = 7;
  for (const int i : {1, 3, 6, 12, 20, 26, 98, 140}) {
    const EpisodePlan plan = plan_episode(kSeed, i, Draw::wide);
    INFO("episode " << i << ": " << describe(plan));
    const EpisodeResult r = run_episode(plan);
    CHECK(r.ending == Ending::completed);
    CHECK(r.presses_made == static_cast<int>(plan.presses.size()));
  }
}

TEST_CASE("control experiment: with the friction check, the pad-edge bound and slip handling off, objects drop") {
  // Episodes 1, 20 and 26 of seed 7 of the wide draw (a polygon of 223 g, a D-profile of 108 g, a
  // box of 154 g at mu 0.47), held to the end with the protections (above), all fell without them
  // when this test was written.
  constexpr std::uint64_t kSeed = 7;
  const EpisodeOptions off{.enforce_friction_check = false, .enforce_pad_edge = false, .enforce_slip_handling = false};
  int falls = 0;
  for (const int i : {1, 20, 26}) {
    const EpisodePlan plan = plan_episode(kSeed, i, Draw::wide);
    const EpisodeResult r = run_episode(plan, off);
    if (r.ending == Ending::fell) ++falls;
    // Nothing the protections guard refuses a turn now.
    CHECK(r.refusals[static_cast<std::size_t>(Refusal::friction)] == 0);
    CHECK(r.refusals[static_cast<std::size_t>(Refusal::pad_edge)] == 0);
    CHECK(r.refusals[static_cast<std::size_t>(Refusal::slip)] == 0);
  }
  CHECK(falls >= 1);
}
