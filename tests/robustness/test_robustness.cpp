// The robustness figures' CI share: fixed sets of the seeded randomized episodes (scripts/robustness
// runs a thousand), judged by the emulator's ground truth, on the v1 draw these sets were chosen
// from (the wide draw's objects are meant to find the controller's limits). With the protections
// every grasped object stays held, whatever the operator presses; the control experiment turns
// them off (the friction check, the pad-edge bound, slip handling),
// and then objects drop from the same kind of episodes.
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

TEST_CASE("control experiment: with the friction check, the pad-edge bound and slip handling off, objects drop") {
  // Without the check about one episode in eight drops its object (scripts/robustness); episodes
  // 32–35 of seed 7 dropped two when this test was written, and none with the check.
  constexpr std::uint64_t kSeed = 7;
  constexpr int kFirst = 32;
  constexpr int kEpisodes = 4;
  const EpisodeOptions off{.enforce_friction_check = false, .enforce_pad_edge = false, .enforce_slip_handling = false};
  int falls = 0;
  for (int i = kFirst; i < kFirst + kEpisodes; ++i) {
    const EpisodePlan plan = plan_episode(kSeed, i, Draw::v1);
    const EpisodeResult r = run_episode(plan, off);
    if (r.ending == Ending::fell) ++falls;
    // Nothing the protections guard refuses a turn now.
    CHECK(r.refusals[static_cast<std::size_t>(Refusal::friction)] == 0);
    CHECK(r.refusals[static_cast<std::size_t>(Refusal::pad_edge)] == 0);
    CHECK(r.refusals[static_cast<std::size_t>(Refusal::slip)] == 0);
  }
  CHECK(falls >= 1);
}
