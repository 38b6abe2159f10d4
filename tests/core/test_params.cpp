// SPDX-License-Identifier: Apache-2.0
// The default configuration is the paper's operating point, and inconsistent values are named.
#include "sdh/params.hpp"

#include <catch2/catch.hpp>

#include <cstring>
#include <functional>
#include <string>

using namespace sdh;
using Catch::Detail::Approx;

TEST_CASE("defaults are usable and are the paper's operating point", "[params]") {
  const CoreConfig config{};
  CHECK(first_config_error(config) == nullptr);
  CHECK(config.hand.proximal_link_mm == 86.5);
  CHECK(config.hand.base_distance_mm == 66.0);
  CHECK(config.hand.tip_pad.arc_center_mm == Vec2(33.5, -45.0));
  CHECK(config.hand.tip_pad.surface_length_mm() == Approx(13 * config.hand.distal_pad.pitch_mm));
  CHECK(config.params.desired_force_n == 2.0);
  CHECK(config.params.friction_coefficient == 0.4);
  CHECK(config.params.force_band.step_mm == 1.0);
  CHECK(rad_to_deg(config.params.turn_step_rad) == Approx(0.25));
}

TEST_CASE("each inconsistency is rejected with the field it concerns", "[params]") {
  struct Case {
    const char* field;
    std::function<void(CoreConfig&)> spoil;
  };
  const Case cases[] = {
      {"proximal_link_mm", [](CoreConfig& c) { c.hand.proximal_link_mm = -1; }},
      {"tip_pad", [](CoreConfig& c) { c.hand.tip_pad.arc_center_mm.x() = 30.0; }},
      {"distal_pad", [](CoreConfig& c) { c.hand.distal_pad.narrow_cols = 7; }},
      {"contact_threshold", [](CoreConfig& c) { c.tactile.contact_threshold = 3600; }},
      {"min_force_n", [](CoreConfig& c) { c.params.force_band.min_n = 2.5; }},
      {"max_force_n", [](CoreConfig& c) { c.params.force_band.max_n = 1.8; }},
      {"distance_step_mm", [](CoreConfig& c) { c.params.force_band.step_mm = 0.0; }},
      {"release_step_mm", [](CoreConfig& c) { c.params.force_band.release_step_mm = 1.5; }},
      {"turn_step", [](CoreConfig& c) { c.params.turn_step_rad = deg_to_rad(10.0); }},
      {"friction_coefficient", [](CoreConfig& c) { c.params.friction_coefficient = std::nan(""); }},
      {"lost_force_n", [](CoreConfig& c) { c.params.lost_force_n = 1.6; }},
      {"open_pose", [](CoreConfig& c) { c.params.open_pose.distal_rad = deg_to_rad(95.0); }},
      {"move_timeout_s", [](CoreConfig& c) { c.params.move_timeout_s = 0.1; }},
      {"pad_tip_margin_mm", [](CoreConfig& c) { c.params.pad_tip_margin_mm = 30.0; }},
      {"pad_joint_margin_mm", [](CoreConfig& c) { c.params.pad_joint_margin_mm = -1.0; }},
      {"slip_creep_mm", [](CoreConfig& c) { c.params.slip.creep_mm = 0.0; }},
      {"slip_force_drop_fraction", [](CoreConfig& c) { c.params.slip.force_drop_fraction = 1.0; }},
      {"slip_rolling_mm", [](CoreConfig& c) { c.params.slip.rolling_mm = std::nan(""); }},
      {"slip_quiet_s", [](CoreConfig& c) { c.params.slip_quiet_s = -1.0; }},
      {"grip_step_n", [](CoreConfig& c) { c.params.grip_step_n = -0.5; }},
      {"max_grip_force_n", [](CoreConfig& c) { c.params.max_grip_force_n = 4.0; }},  // below F_max
      {"carry_force_n", [](CoreConfig& c) { c.params.carry_force_n = 7.0; }},        // within half the band of max_grip
      {"uncertainty_per_turn", [](CoreConfig& c) { c.params.uncertainty_per_turn = -0.1; }},
      {"uncertainty_per_friction_refusal", [](CoreConfig& c) { c.params.uncertainty_per_friction_refusal = -0.1; }},
      {"trusted_uncertainty_deg", [](CoreConfig& c) { c.params.trusted_uncertainty_rad = 0.0; }},
  };
  for (const Case& c : cases) {
    CoreConfig config{};
    c.spoil(config);
    const char* error = first_config_error(config);
    INFO(c.field);
    REQUIRE(error != nullptr);
    CHECK(std::string(error).find(c.field) != std::string::npos);
  }
}
