// SPDX-License-Identifier: Apache-2.0
// The paper's Examples 1–7 against the emulated hand in lockstep: each shipped object is grasped
// where the pads happen to meet it, turned counter-clockwise until the controller refuses, pushed
// on at that limit, turned clockwise to the other limit, turned back and forth, and released. The
// emulator's ground truth (never seen by the daemon) judges it: no fall, the object stays put
// while refused turns keep coming, and the orientation estimate within 2° of the true rotation.
#include "control_rig.hpp"
#include "sdh/acceptance.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

using namespace daemon_test;

namespace {

/// The corners of the object's outline where the truth puts it (Σ_O, mm); none for a round one.
std::vector<Vec2> corners_mm(const sim::ObjectSpec& object, const sim::GroundTruth& truth) {
  std::vector<sim::Vertex2> outline = object.vertices;  // a prism's, about its centroid
  if (object.kind == sim::ObjectKind::box) {
    const double w = 0.5 * object.width_mm;
    const double h = 0.5 * object.height_mm;
    outline = {{-w, -h}, {w, -h}, {w, h}, {-w, h}};
  } else if (object.kind != sim::ObjectKind::prism) {
    outline.clear();
  }
  const double c = std::cos(truth.object_angle_rad);
  const double s = std::sin(truth.object_angle_rad);
  std::vector<Vec2> corners;
  for (const sim::Vertex2& v : outline) {
    corners.emplace_back(truth.object_x_mm + c * v.x_mm - s * v.z_mm, truth.object_z_mm + s * v.x_mm + c * v.z_mm);
  }
  return corners;
}

/// What one session saw, step by step.
class Session {
 public:
  explicit Session(const std::string& object) : rig(object), object_(scenario(object).object) {
    rig.after_tick = [this] { watch(rig.control->last_outputs()); };
  }

  void grasp() {
    REQUIRE(rig.run_until(20.0, [&] { return rig.control->ready(); }));
    REQUIRE(rig.request(Verb::close).ok);
    REQUIRE(rig.run_until(15.0, [&] { return rig.state() == State::grasp; }));
    // The fingertip pads hold it, and nothing else touches it.
    const sim::GroundTruth& t = rig.simulator.truth();
    CHECK(t.pads[1].contact);
    CHECK(t.pads[3].contact);
    CHECK_FALSE(t.pads[0].contact);
    CHECK_FALSE(t.pads[2].contact);
  }

  /// One operator key press; true when the core executed it.
  /// One press; refused for a slip (turns wait until the grip is still), the operator waits that
  /// out and presses again, as the client tells them to.
  bool turn(Verb verb) {
    for (int attempt = 0; attempt < 5; ++attempt) {
      const int moves_before = moves;
      const int slip_refusals_before = refusals[static_cast<std::size_t>(Refusal::slip)];
      REQUIRE(rig.request(verb, 1).ok);
      REQUIRE(rig.run_until(10.0, [&] { return rig.control->queued_steps() == 0 && rig.state() == State::grasp; }));
      check_step();
      if (refusals[static_cast<std::size_t>(Refusal::slip)] == slip_refusals_before) return moves > moves_before;
      rig.run_for(rig.config.core.params.slip_quiet_s);
    }
    return false;
  }

  /// Turns until `refusals_in_a_row` presses in a row were refused; returns the true angle there.
  double turn_to_limit(Verb verb, int refusals_in_a_row, int max_presses) {
    int refused = 0;
    for (int n = 0; n < max_presses && refused < refusals_in_a_row; ++n) refused = turn(verb) ? 0 : refused + 1;
    REQUIRE(refused == refusals_in_a_row);
    return true_angle_deg();
  }

  double true_angle_deg() const { return rad_to_deg(rig.simulator.truth().object_angle_rad) - grasped_truth_deg; }

  ControlRig rig;
  int moves = 0;
  int presses = 0;
  int force_in_band = 0;
  int unexplained_refusals = 0;
  std::array<int, 16> refusals{};  ///< by reason
  int slips = 0;                   ///< seen by the core's slip detector
  /// How near the pads' ends the contacts came while held (measured, from the joint end).
  double min_along_mm = std::numeric_limits<double>::infinity();
  double max_along_mm = -std::numeric_limits<double>::infinity();
  bool every_move_passed_friction = true;
  double max_error_deg = 0.0;
  double grasped_truth_deg = 0.0;
  /// The closest a fingertip contact came to a corner of the object while it was held.
  double min_corner_distance_mm = std::numeric_limits<double>::infinity();

 private:
  void watch(const Outputs& out) {
    watch_corners();
    if (out.event == Event::grasped) grasped_truth_deg = rad_to_deg(rig.simulator.truth().object_angle_rad);
    if (out.event == Event::turn_started) {
      ++moves;
      every_move_passed_friction = every_move_passed_friction && out.planned_friction && out.planned_friction->holds;
    }
    if (out.event == Event::turn_refused) ++refusals[static_cast<std::size_t>(out.refusal)];
    if (out.event == Event::turn_refused && !acceptance::is_limit_refusal(to_string(out.refusal)) &&
        out.refusal != Refusal::slip) {
      ++unexplained_refusals;
    }
    if (out.slip.detected()) ++slips;
    if (out.grasp_established && out.both_contacts) {
      for (const double along : out.contact_along_mm) {
        min_along_mm = std::min(min_along_mm, along);
        max_along_mm = std::max(max_along_mm, along);
      }
    }
  }
  // A pad on a corner is a fragile grasp: the corner may slip past the pad's end.
  void watch_corners() {
    const sim::GroundTruth& t = rig.simulator.truth();
    const State state = rig.state();
    if (state != State::grasp && state != State::turn_cw && state != State::turn_ccw) return;
    const std::vector<Vec2> corners = corners_mm(object_, t);
    for (const int pad : {1, 3}) {
      if (!t.pads[pad].contact) continue;
      const Vec2 contact(t.pads[pad].point_x_mm, t.pads[pad].point_z_mm);
      for (const Vec2& corner : corners) {
        min_corner_distance_mm = std::min(min_corner_distance_mm, (contact - corner).norm());
      }
    }
  }
  void check_step() {
    ++presses;
    REQUIRE_FALSE(rig.dropped());
    const Telemetry& t = rig.telemetry();
    const double error = std::abs(t.orientation_deg - true_angle_deg());
    max_error_deg = std::max(max_error_deg, error);
    // In the band the core held the grip in (the carry grip's, raised by slips), or below it with
    // the targets pressed as far as max_squeeze_mm lets them: a compliant object gives no more.
    const bool at_squeeze_limit =
        t.squeeze_mm >= rig.config.core.params.max_squeeze_mm && t.grasp_force_n <= t.force_band_n[0];
    if (at_squeeze_limit || (t.grasp_force_n > t.force_band_n[0] && t.grasp_force_n < t.force_band_n[1]))
      ++force_in_band;
  }

  const sim::ObjectSpec object_;
};

}  // namespace

TEST_CASE("each shipped object turned to both limits and back, held throughout, estimate within 2°") {
  const std::string object = GENERATE(as<std::string>{}, "wood_cylinder", "plastic_cylinder", "wood_block",
                                      "wood_prism", "cardboard_box", "plastic_ellipse");
  INFO(object);
  Session s(object);
  s.grasp();
  const auto refusals_and_slips = [&] {
    std::string text = std::to_string(s.slips) + " slips; refusals:";
    for (std::size_t r = 0; r < s.refusals.size(); ++r) {
      if (s.refusals[r] > 0)
        text += std::string(" ") + to_string(static_cast<Refusal>(r)) + " " + std::to_string(s.refusals[r]);
    }
    return text;
  };

  // Examples 1–6: counter-clockwise to the limit, pushed on there (the paper's steps 175–186).
  // At the edge of the cone the measured contacts' noise may let one more step pass the check
  // now and then (and so may a force adjustment there); the object must stay put all the same.
  const double ccw_limit_deg = s.turn_to_limit(Verb::ccw, 10, 240);
  // Flat sides turn least: the curved pads roll along them, about 1.7 mm per degree, and the
  // line between the contacts tilts out of the cone of μ = 0.4 after some 2.2° (the round objects
  // go past 10°).
  CHECK(ccw_limit_deg > acceptance::kMinLimitDeg);
  const int moves_at_limit = s.moves;
  for (int n = 0; n < 20; ++n) s.turn(Verb::ccw);
  CHECK(s.moves - moves_at_limit <= 5);
  CHECK(std::abs(s.true_angle_deg() - ccw_limit_deg) < 0.6);

  // Back, clockwise, to the other limit.
  const double cw_limit_deg = s.turn_to_limit(Verb::cw, 10, 480);
  CHECK(cw_limit_deg < -acceptance::kMinLimitDeg);
  const int moves_at_cw_limit = s.moves;
  for (int n = 0; n < 20; ++n) s.turn(Verb::cw);
  CHECK(s.moves - moves_at_cw_limit <= 5);
  CHECK(std::abs(s.true_angle_deg() - cw_limit_deg) < 0.6);

  // Example 7: away from the limit, alternating presses are each followed.
  for (int n = 0; n < 8; ++n) CHECK(s.turn(Verb::ccw));
  for (int n = 0; n < 12; ++n) CHECK(s.turn(n % 2 == 0 ? Verb::cw : Verb::ccw));

  // The README's limits table comes from these lines.
  std::printf(
      "%s: limits %+.1f° / %+.1f°, estimate error max %.2f°, force in band (or at the squeeze limit) %.1f%% of %d "
      "presses, "
      "contacts %.1f–%.1f mm along the pads, %s\n",
      object.c_str(), ccw_limit_deg, cw_limit_deg, s.max_error_deg, 100.0 * s.force_in_band / s.presses, s.presses,
      s.min_along_mm, s.max_along_mm, refusals_and_slips().c_str());
  INFO(refusals_and_slips());
  CHECK(s.every_move_passed_friction);
  CHECK(s.unexplained_refusals == 0);
  // None of these objects really slips (the estimate stays within 2° of the truth); the detector
  // may take a flat side's roll at the cone's edge for one now and then.
  CHECK(s.slips <= 2);
  CHECK(s.max_error_deg < acceptance::kMaxEstimateErrorDeg);
  CHECK(s.min_corner_distance_mm > 1.0);  // measured 2.3 mm (the prism at a limit) and more; 0.01 mm on a corner
  CHECK(s.force_in_band >= acceptance::kMinForceInBand * s.presses);
  REQUIRE(s.rig.request(Verb::open).ok);
  CHECK(s.rig.run_until(10.0, [&] { return s.rig.state() == State::init; }));
}
