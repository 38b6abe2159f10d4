// SPDX-License-Identifier: Apache-2.0
// The joint readings the daemon believes, on a link that damages the hand's replies (corrupted
// and duplicated bytes, as sdh-sim --corrupt-rate and --duplicate-rate do): the orientation
// estimate never jumps where the object, by the emulator's truth, did not turn. Without the
// reading gate the first of these sessions read a jump of 164°.
#include "control_rig.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace daemon_test;

namespace {

constexpr double kRadToDeg = 57.29577951308232;
/// The estimate follows the measured contacts, not the truth: even on a clean link it moves up to
/// 0.07° more or less than the truth in one tick while a step is carried out.
constexpr double kMaxUnexplainedJump_deg = 0.1;
/// A tick is judged only when its joint reading and the one of the tick before are this fresh:
/// after a lost reply (0.15 s without a reading on CAN, its timeout and the drain) the estimate
/// catches up at once with where the fingers went meanwhile, which is no damaged reading believed.
constexpr double kFreshReading_s = 0.05;

/// The largest change of the estimate from one tick to the next beyond the truth's change over
/// the same tick, while the core holds or turns the object on fresh readings.
struct JumpWatch {
  double worst_deg = 0.0;
  double last_estimate_deg = NAN;
  double last_truth_deg = NAN;

  void observe(const Telemetry& t, double truth_deg, bool judged) {
    if (judged && std::isfinite(last_estimate_deg)) {
      worst_deg = std::max(worst_deg, std::abs((t.orientation_deg - last_estimate_deg) - (truth_deg - last_truth_deg)));
    }
    last_estimate_deg = judged ? t.orientation_deg : NAN;
    last_truth_deg = truth_deg;
  }
};

struct DamagedSession {
  double worst_jump_deg = 0.0;
  std::uint64_t bytes_damaged = 0;
  std::uint64_t rejected = 0;
  FaultSet faults;
  bool dropped = false;
};

/// Grasps the wood cylinder on a clean link, then damages each byte of the hand's replies with
/// probability `rate` (corrupted, and as often duplicated) while the object is held 5 s, turned
/// six steps and held 5 s more.
DamagedSession damaged_session(double rate) {
  ControlRig rig("wood_cylinder");
  REQUIRE(rig.run_until(20.0, [&] { return rig.control->ready(); }));
  REQUIRE(rig.request(Verb::close).ok);
  REQUIRE(rig.run_until(15.0, [&] { return rig.state() == State::grasp; }));
  sim::FaultConfig faults;
  faults.outgoing.corrupt = rate;
  faults.outgoing.duplicate = rate;
  faults.seed = 7;
  rig.inject_joint_faults(faults);
  JumpWatch watch;
  rig.after_tick = [&] {
    const State state = rig.state();
    const bool holding =
        state == State::grasp || state == State::turn_cw || state == State::turn_ccw || state == State::move;
    const bool fresh = rig.now_s - rig.control->joint_link().reading_s() <= kFreshReading_s;
    watch.observe(rig.telemetry(), rig.simulator.truth().object_angle_rad * kRadToDeg, holding && fresh);
  };
  rig.run_for(5.0);
  rig.request(Verb::ccw, 6);
  rig.run_for(5.0);
  const auto damaged = rig.joint_faults->counters();
  return {watch.worst_deg, damaged.corrupted + damaged.duplicated, rig.control->joint_link().reading_gate().rejected(),
          rig.telemetry().faults, rig.dropped()};
}

}  // namespace

TEST_CASE("joint replies damaged at any rate up to 0.2 a byte never make the estimate jump") {
  for (const double rate : {0.002, 0.01, 0.05, 0.1, 0.2}) {
    INFO("damage rate " << rate);
    const DamagedSession s = damaged_session(rate);
    CHECK(s.bytes_damaged > 50);
    CHECK(s.rejected > 0);
    CHECK(s.worst_jump_deg <= kMaxUnexplainedJump_deg);
    CHECK_FALSE(s.dropped);
  }
}

TEST_CASE("a reply in ten damaged is weeded out without a reading fault, and most of them damaged latch one") {
  // 0.002 a byte damages about one `pos` reply in ten: the readings between carry the link on.
  const DamagedSession light = damaged_session(0.002);
  CHECK_FALSE(light.faults.has(Fault::joint_readings_implausible));
  // A damaged status byte is asked about again (sdh2::Exchange) instead of read as a refusal.
  CHECK_FALSE(light.faults.has(Fault::hand_error));
  // Not hand_link_timeout: lost `pos` replies cost 0.15 s each on CAN now, but a lost `m` reply
  // (ASCII, 1 s timeout) in a turn step costs 1.05 s without a reading, and at this rate that
  // happens within the session.
  const DamagedSession heavy = damaged_session(0.05);
  CHECK(heavy.faults.has(Fault::joint_readings_implausible));
}
