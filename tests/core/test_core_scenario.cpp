// SPDX-License-Identifier: Apache-2.0
// A whole operator session on the quasi-static plant: grasp, turn to both limits, alternate,
// open. The plant is crude (see quasi_static_plant.hpp); the emulator's tests go further.
#include "scenario.hpp"

#include <catch2/catch.hpp>

#include <array>

using namespace sdh;
using namespace sdh::test;
using Catch::Detail::Approx;

namespace {
const std::vector<Presses> kSession = {
    {Command::close, 1},   {Command::turn_ccw, 120}, {Command::turn_cw, 240}, {Command::turn_ccw, 1},
    {Command::turn_cw, 1}, {Command::turn_ccw, 1},   {Command::turn_cw, 1},   {Command::open, 1},
};
int refusals(const ScenarioSummary& s, Refusal r) { return s.refusals[static_cast<int>(r)]; }
}  // namespace

TEST_CASE("grasp and turn to both limits without a fall", "[scenario]") {
  // Tilted faces put the initial contacts at unknown, uneven places on the pads; uneven ones
  // start nearer one side of the friction cone, so they turn further one way than the other.
  const std::array<std::array<double, 2>, 4> tilts{{{0.0, 0.0}, {5.0, 5.0}, {-4.0, 2.0}, {4.0, -2.0}}};
  for (const auto& tilt : tilts) {
    for (const double width : {22.0, 34.0}) {
      SlabObject object;
      object.width_mm = width;
      object.face_tilt_rad = {deg_to_rad(tilt[0]), deg_to_rad(tilt[1])};
      const ScenarioSummary s = run_scenario(CoreConfig{}, object, kSession, 0.01);
      INFO("faces tilted " << tilt[0] << "° and " << tilt[1] << "°, width " << width << "; refused for a slip "
                           << refusals(s, Refusal::slip) << ", at a pad's edge " << refusals(s, Refusal::pad_edge));
      CHECK(s.grasped);
      CHECK_FALSE(s.dropped);
      CHECK(s.every_move_passed_friction);
      CHECK(s.executed_turns > 20);
      // Pressing on at a limit: refused with a reason, never executed anyway.
      CHECK(s.refused_turns > 50);
      CHECK(refusals(s, Refusal::friction) + refusals(s, Refusal::joint_limit) + refusals(s, Refusal::unreachable) ==
            s.refused_turns);
      CHECK(s.max_orientation_rad - s.min_orientation_rad > deg_to_rad(15.0));
      if (tilt[0] == tilt[1]) {  // symmetric: as far one way as the other
        CHECK(s.max_orientation_rad == Approx(-s.min_orientation_rad).margin(deg_to_rad(0.3)));
      }
      // No rolling in this plant, so the estimate must be exact here.
      CHECK(s.max_estimate_error_rad < 1e-6);
    }
  }
}

TEST_CASE("at a limit the object stays put while commands keep coming", "[scenario]") {
  SlabObject object;
  double at_limit = 0.0;
  int refused_in_a_row = 0, longest_run = 0;
  double drift_at_limit = 0.0;
  run_scenario(CoreConfig{}, object, {{Command::close, 1}, {Command::turn_ccw, 300}}, 0.01, [&](const ScenarioStep& s) {
    if (s.out.event == Event::turn_refused) {
      if (refused_in_a_row++ == 0) at_limit = s.out.orientation_rad;
      drift_at_limit = std::max(drift_at_limit, std::abs(s.out.orientation_rad - at_limit));
      longest_run = std::max(longest_run, refused_in_a_row);
    } else if (s.out.event == Event::turn_started) {
      refused_in_a_row = 0;
    }
  });
  CHECK(longest_run > 100);
  CHECK(drift_at_limit < 1e-9);
}

TEST_CASE("control: without the friction check the same sessions drop the object", "[scenario]") {
  CoreConfig reckless{};
  reckless.params.friction_coefficient = 100.0;  // a cone of 89.4°: the check never refuses
  int drops = 0;
  for (const double tilt_deg : {-4.0, 0.0, 4.0, 8.0}) {
    SlabObject object;
    object.face_tilt_rad = {deg_to_rad(tilt_deg), deg_to_rad(-tilt_deg / 2)};
    drops += run_scenario(reckless, object, kSession, 0.01).dropped;
  }
  CHECK(drops >= 3);
}
