// SPDX-License-Identifier: Apache-2.0
// The control tick against the emulated hand in lockstep: bring-up, the operator's commands,
// faults and their clearing, and a restart that finds the grasp still held. "Never drops" is the
// emulator's ground truth, which the daemon never sees.
#include "control_rig.hpp"
#include "reply_text.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace daemon_test;
using Catch::Detail::Approx;

namespace {

/// Brings the hand up and grasps the scenario's object.
void grasp(ControlRig& rig) {
  REQUIRE(rig.run_until(20.0, [&] { return rig.control->ready(); }));
  const OperatorReply close = rig.request(Verb::close);
  REQUIRE(close.ok);
  REQUIRE(rig.run_until(15.0, [&] { return rig.state() == State::grasp; }));
  REQUIRE_FALSE(rig.dropped());
}

/// Waits until every queued turn step has been carried out and the core holds again.
bool turns_done(ControlRig& rig, double timeout_s) {
  return rig.run_until(timeout_s, [&] { return rig.control->queued_steps() == 0 && rig.state() == State::grasp; });
}

}  // namespace

TEST_CASE("motion commands before the hand is up are answered not_ready") {
  ControlRig rig("wood_cylinder");
  const OperatorReply close = rig.request(Verb::close);
  CHECK_FALSE(close.ok);
  CHECK(close.error == CommandError::not_ready);
  const OperatorReply cw = rig.request(Verb::cw, 3);
  CHECK(cw.error == CommandError::not_ready);
  CHECK(rig.control->joint_link().phase() != LinkPhase::up);
}

TEST_CASE("bring-up reads the hand, grasp, turn both ways and open without dropping the object") {
  ControlRig rig("wood_cylinder");
  REQUIRE(rig.run_until(20.0, [&] { return rig.control->ready(); }));
  CHECK(rig.control->joint_link().version() == "0.0.3.3");
  CHECK(rig.control->joint_link().max_angles_deg()[1] == Approx(90.0));
  CHECK(rig.telemetry().joint_link == LinkPhase::up);
  CHECK(rig.telemetry().tactile_link == LinkPhase::up);
  CHECK(rig.telemetry().faults.empty());

  const OperatorReply turn_early = rig.request(Verb::ccw, 2);
  CHECK(turn_early.error == CommandError::refused);
  CHECK(turn_early.refusal == Refusal::not_grasped);

  grasp(rig);
  const double grasped_deg = rig.telemetry().orientation_deg;
  CHECK(rig.telemetry().grasp_force_n > 1.0);

  // Each step is carried out (S_turn → S_move → S_grasp) or refused with a reason; the core's
  // estimate follows the measured contacts. How well it tracks the object's true angle is a
  // measurement of the method on this emulator, not a property of the daemon.
  const OperatorReply ccw = rig.request(Verb::ccw, 8);
  REQUIRE(ccw.ok);
  CHECK(ccw.steps == 8);
  CHECK(ccw.queued >= 1);
  REQUIRE(turns_done(rig, 20.0));
  const int ccw_moves = rig.count(Event::move_done) + rig.count(Event::move_timeout);
  CHECK(ccw_moves + rig.count(Event::turn_refused) >= 1);
  CHECK(ccw_moves >= 2);
  CHECK(std::abs(rig.telemetry().orientation_deg - grasped_deg) > 0.25);
  CHECK_FALSE(rig.dropped());

  REQUIRE(rig.request(Verb::cw, 16).ok);
  REQUIRE(turns_done(rig, 30.0));
  CHECK(rig.count(Event::move_done) + rig.count(Event::move_timeout) >= ccw_moves + 2);
  CHECK_FALSE(rig.dropped());

  const OperatorReply again = rig.request(Verb::close);
  CHECK(again.error == CommandError::refused);
  CHECK(again.refusal == Refusal::already_grasped);

  REQUIRE(rig.request(Verb::open).ok);
  CHECK(rig.run_until(10.0, [&] { return rig.state() == State::init; }));
  CHECK(rig.control->counters().replies_dropped == 0);
}

TEST_CASE("a burst beyond the queue bound is refused whole, and stop cancels what waits") {
  DaemonConfig config;
  config.max_queued_steps = 10;
  ControlRig rig("wood_cylinder", config);
  grasp(rig);
  REQUIRE(rig.request(Verb::cw, 6).ok);
  const OperatorReply full = rig.request(Verb::cw, 6);
  CHECK(full.error == CommandError::queue_full);
  CHECK(full.max_queued == 10);
  const int waiting = rig.control->queued_steps();
  CHECK(waiting <= 6);
  const OperatorReply stop = rig.request(Verb::stop);
  CHECK(stop.ok);
  CHECK(stop.cancelled == waiting);
  CHECK(rig.control->queued_steps() == 0);
  rig.run_for(1.0);
  CHECK(rig.state() == State::grasp);
  CHECK_FALSE(rig.dropped());
}

TEST_CASE("a silent joint controller latches hand_link_timeout, the object stays held, clear resumes") {
  ControlRig rig("wood_cylinder");
  grasp(rig);
  REQUIRE(rig.request(Verb::ccw, 20).ok);
  rig.run_for(0.3);
  rig.joints_silent = true;
  REQUIRE(rig.run_until(2.0, [&] { return rig.control->faults().has(Fault::hand_link_timeout); }));
  CHECK(rig.control->queued_steps() == 0);  // faults drop the waiting steps
  const OperatorReply turn = rig.request(Verb::cw);
  CHECK(turn.error == CommandError::faulted);
  CHECK(turn.faults.has(Fault::hand_link_timeout));
  const OperatorReply early = rig.request(Verb::clear);
  CHECK(early.error == CommandError::fault_persists);
  rig.run_for(3.0);
  CHECK_FALSE(rig.dropped());  // the firmware held its last targets

  rig.joints_silent = false;
  REQUIRE(rig.run_until(5.0, [&] { return rig.telemetry().joints_age_s < 0.1; }));
  const OperatorReply clear = rig.request(Verb::clear);
  CHECK(clear.ok);
  CHECK(rig.control->faults().empty());
  rig.run_for(1.0);
  REQUIRE(rig.state() == State::grasp);
  REQUIRE(rig.request(Verb::cw, 2).ok);
  CHECK(turns_done(rig, 10.0));
  CHECK_FALSE(rig.dropped());
}

TEST_CASE("two joint replies lost in a row are ridden through, and a link that stays dead latches hand_link_timeout") {
  ControlRig rig("wood_cylinder");
  grasp(rig);
  const double latch_s = rig.config.joint_link_timeout_s;
  // The hand falls silent, and speaks again once the joint link has timed out twice in a row.
  rig.inject_joint_faults({});
  const std::uint64_t timeouts = rig.control->joint_link().exchange().counters().timeouts;
  rig.joint_faults->set_silence({rig.now_s, 1e9});
  double longest_gap_s = 0.0;
  const auto watch = [&] {
    if (rig.control->joint_link().exchange().counters().timeouts == timeouts + 2) rig.joint_faults->set_silence({});
    longest_gap_s = std::max(longest_gap_s, rig.now_s - rig.control->joint_link().reading_s());
  };
  rig.after_tick = watch;
  rig.after_service = watch;
  rig.run_for(3.0);
  CHECK(rig.control->joint_link().exchange().counters().timeouts == timeouts + 2);
  // Each lost reply costs its 0.1 s timeout and the 50 ms drain on CAN; Schunk's 0.5 s drain made
  // it 1.2 s.
  CHECK(longest_gap_s < 0.4);
  CHECK_FALSE(rig.control->faults().has(Fault::hand_link_timeout));
  CHECK(rig.state() == State::grasp);

  // Silent for good: the fault comes once no reading has come for joint_link_timeout_s.
  rig.after_tick = rig.after_service = nullptr;
  const double silent_from_s = rig.now_s;
  rig.joint_faults->set_silence({rig.now_s, 1e9});
  REQUIRE(rig.run_until(2.0, [&] { return rig.control->faults().has(Fault::hand_link_timeout); }));
  CHECK(rig.now_s - silent_from_s == Approx(latch_s).margin(0.05));
  CHECK_FALSE(rig.dropped());
}

TEST_CASE("a silent tactile controller latches tactile_stale: nothing moves until open, which lets go") {
  ControlRig rig("wood_cylinder");
  grasp(rig);
  rig.tactile_silent = true;
  REQUIRE(rig.run_until(2.0, [&] { return rig.control->faults().has(Fault::tactile_stale); }));
  CHECK(rig.request(Verb::cw).error == CommandError::faulted);
  CHECK(rig.request(Verb::close).error == CommandError::faulted);
  rig.run_for(2.0);
  CHECK_FALSE(rig.dropped());
  CHECK(rig.state() == State::grasp);
  // The joint link still carries targets: the operator can let go of the object.
  REQUIRE(rig.request(Verb::open).ok);
  REQUIRE(rig.run_until(10.0, [&] { return rig.state() == State::init; }));
  CHECK(rig.dropped());                                    // nobody holds it under the hand
  CHECK(rig.control->faults().has(Fault::tactile_stale));  // still latched: nothing else moves
  CHECK(rig.request(Verb::close).error == CommandError::faulted);
  const OperatorReply clear = rig.request(Verb::clear);
  CHECK(clear.error == CommandError::fault_persists);
  CHECK(clear.faults.has(Fault::tactile_stale));
}

TEST_CASE("tactile frames stamped back in time are not believed, latch tactile_frames_implausible, and clear") {
  ControlRig rig("wood_cylinder");
  grasp(rig);
  const std::uint64_t reduced = rig.control->tactile_link().counters().frames;
  REQUIRE(rig.control->tactile_link().client().latest_frame());
  // The controller's clock goes back an hour and runs on from there: its frames, a second of
  // them at its rate, what the pads feel but stamped before the last frame believed.
  rig.tactile_silent = true;
  std::uint32_t stamp_ms = rig.control->tactile_link().client().latest_frame()->timestamp_ms - 3'600'000;
  for (int i = 0; i < 30; ++i) {
    rig.send_tactile_frame(stamp_ms += 33);
    rig.run_for(1.0 / 30.0);
  }
  const TactileFrameGate& gate = rig.control->tactile_link().frame_gate();
  CHECK(gate.rejected() == 30);
  REQUIRE(gate.last_rejection());
  CHECK(gate.last_rejection()->kind == RejectedFrame::Kind::backwards);
  CHECK(rig.control->tactile_link().counters().frames == reduced);  // none reached the contacts
  CHECK(rig.control->faults().has(Fault::tactile_frames_implausible));
  CHECK(rig.control->faults().has(Fault::tactile_stale));  // and the contacts grew old
  CHECK(rig.request(Verb::clear).error == CommandError::fault_persists);
  CHECK_FALSE(rig.dropped());

  // The controller's own frames again: once most of the last 32 are believed, clear takes.
  rig.tactile_silent = false;
  rig.run_for(1.5);
  CHECK(gate.rejected() == 30);
  CHECK(rig.request(Verb::clear).ok);
  CHECK(rig.control->faults().empty());
  CHECK_FALSE(rig.dropped());
}

TEST_CASE("with the joint controller silent, open is refused too: nothing could carry it") {
  ControlRig rig("wood_cylinder");
  grasp(rig);
  rig.joints_silent = true;
  REQUIRE(rig.run_until(2.0, [&] { return rig.control->faults().has(Fault::hand_link_timeout); }));
  CHECK(rig.request(Verb::open).error == CommandError::faulted);
  rig.run_for(1.0);
  CHECK_FALSE(rig.dropped());  // the firmware holds its last targets
  // Back on the line, open lets go before anyone clears.
  rig.joints_silent = false;
  REQUIRE(rig.run_until(5.0, [&] { return rig.telemetry().joints_age_s < 0.1; }));
  REQUIRE(rig.run_until(5.0, [&] { return rig.request(Verb::open).ok; }));
  REQUIRE(rig.run_until(10.0, [&] { return rig.state() == State::init; }));
  CHECK(rig.control->faults().has(Fault::hand_link_timeout));
}

TEST_CASE("a restarted daemon finds the grasp the firmware still holds and resumes it") {
  ControlRig rig("wood_cylinder");
  grasp(rig);
  REQUIRE(rig.request(Verb::ccw, 4).ok);
  REQUIRE(turns_done(rig, 10.0));
  rig.run_for(0.5);

  // A new daemon on the same hand: the old one's targets are still the firmware's.
  rig.control = std::make_unique<ControlTick>(rig.config, rig.queues);
  REQUIRE(rig.run_until(20.0, [&] { return rig.control->ready() && rig.control->counters().core_steps > 0; }));
  CHECK(rig.control->resumed_grasp());
  CHECK(rig.state() == State::grasp);
  CHECK(rig.telemetry().orientation_deg == Approx(0.0).margin(0.3));  // a fresh reference
  rig.run_for(2.0);
  CHECK_FALSE(rig.dropped());
  REQUIRE(rig.request(Verb::cw, 4).ok);
  CHECK(turns_done(rig, 10.0));
  CHECK_FALSE(rig.dropped());
}

TEST_CASE("a fresh daemon on an empty hand stays in init") {
  ControlRig rig("wood_cylinder");
  REQUIRE(rig.run_until(20.0, [&] { return rig.control->ready() && rig.control->counters().core_steps > 0; }));
  CHECK_FALSE(rig.control->resumed_grasp());
  CHECK(rig.state() == State::init);
}

TEST_CASE("bus-off latches a fault that clears only once the controller is back on the bus") {
  ControlRig rig("wood_cylinder");
  grasp(rig);
  rig.joints_bus_off = true;
  rig.run_for(0.05);
  CHECK(rig.control->faults().has(Fault::bus_off));
  CHECK(rig.request(Verb::clear).error == CommandError::fault_persists);
  rig.run_for(1.0);
  CHECK_FALSE(rig.dropped());
  rig.joints_bus_off = false;
  CHECK(rig.request(Verb::clear).ok);
  CHECK(rig.control->faults().empty());
}

TEST_CASE("a target the firmware refuses latches hand_error, named in the reply, and clear resumes") {
  sim::Sdh2ServerConfig firmware;
  // The fingers' proximal axes may not bend inwards past -10° (they rest open at about -15°):
  // closing asks for more before the pads reach the object.
  firmware.identity.max_angles_deg = {90, -10, 90, 90, 90, -10, 90};
  ControlRig rig("wood_cylinder", {}, firmware);
  REQUIRE(rig.run_until(20.0, [&] { return rig.control->ready(); }));
  REQUIRE(rig.request(Verb::close).ok);
  REQUIRE(rig.run_until(10.0, [&] { return rig.control->faults().has(Fault::hand_error); }));
  // The refused `p` is not followed by an `m`, and nothing more moves while the fault is latched.
  const std::uint64_t moves = rig.sdh2_server.counters().moves;
  rig.run_for(1.0);
  CHECK(rig.sdh2_server.counters().moves == moves);
  const OperatorReply refused = rig.request(Verb::close);
  CHECK(refused.error == CommandError::faulted);
  CHECK(refused.hand_error.command == sdh2::Command::p);
  CHECK(refused.hand_error.code != sdh2::ReturnCode::ok);
  CHECK(rig.control->joint_link().counters().hand_errors >= 1);
  // The joint link carries targets: open is taken while the fault is latched.
  REQUIRE(rig.request(Verb::open).ok);
  REQUIRE(rig.run_until(10.0, [&] { return rig.state() == State::init; }));
  const OperatorReply clear = rig.request(Verb::clear);
  CHECK(clear.ok);  // the refusal was momentary
  REQUIRE(rig.request(Verb::close).ok);
}

TEST_CASE("a measured angle outside the hand's limits latches joint_limit while it lasts") {
  sim::Sdh2ServerConfig firmware;
  // The fingers rest open at about -15°; a lower limit of -10° puts them outside it.
  firmware.identity.min_angles_deg = {0, -10, -90, -90, -90, -10, -90};
  ControlRig rig("wood_cylinder", {}, firmware);
  REQUIRE(rig.run_until(20.0, [&] { return rig.control->ready(); }));
  rig.run_for(0.1);
  CHECK(rig.control->faults().has(Fault::joint_limit));
  CHECK(rig.request(Verb::clear).error == CommandError::fault_persists);
  CHECK(rig.request(Verb::close).error == CommandError::faulted);
  CHECK(rig.state() == State::init);
}

TEST_CASE("while a fault is latched no move starts, not even one computed just before it") {
  ControlRig rig("wood_cylinder");
  REQUIRE(rig.run_until(20.0, [&] { return rig.control->ready(); }));
  REQUIRE(rig.request(Verb::close).ok);
  rig.run_for(0.3);  // closing: a target step every tick, a move every time the last one ends
  rig.joints_bus_off = true;
  rig.run_for(0.02);
  REQUIRE(rig.control->faults().has(Fault::bus_off));
  const std::uint64_t moves = rig.sdh2_server.counters().moves;
  rig.run_for(2.0);
  CHECK(rig.sdh2_server.counters().moves == moves);
}

TEST_CASE("a joint link silent for several requests is brought up again, and sends nothing old") {
  ControlRig rig("wood_cylinder");
  grasp(rig);
  const std::uint64_t bringups = rig.control->joint_link().counters().bringups;
  rig.joints_silent = true;
  REQUIRE(rig.run_until(10.0, [&] { return rig.control->joint_link().counters().bringups > bringups; }));
  const std::uint64_t moves = rig.sdh2_server.counters().moves;
  rig.joints_silent = false;
  REQUIRE(rig.run_until(10.0, [&] { return rig.control->joint_link().phase() == LinkPhase::up; }));
  rig.run_for(1.0);
  CHECK(rig.sdh2_server.counters().moves == moves);  // still faulted: nothing moves
  CHECK_FALSE(rig.dropped());
  REQUIRE(rig.request(Verb::clear).ok);
  rig.run_for(0.5);
  CHECK(rig.state() == State::grasp);  // the new core took over the grasp the hand holds
  CHECK_FALSE(rig.dropped());
}

TEST_CASE("a fault that outlasts the close timeout does not open the hand when cleared") {
  ControlRig rig("wood_cylinder");
  REQUIRE(rig.run_until(20.0, [&] { return rig.control->ready(); }));
  REQUIRE(rig.request(Verb::close).ok);
  rig.run_for(0.2);
  rig.tactile_silent = true;
  REQUIRE(rig.run_until(2.0, [&] { return rig.control->faults().has(Fault::tactile_stale); }));
  rig.run_for(rig.config.core.params.close_timeout_s + 1.0);
  rig.tactile_silent = false;
  REQUIRE(rig.run_until(15.0, [&] { return rig.telemetry().tactile_age_s < 0.1; }));
  REQUIRE(rig.request(Verb::clear).ok);
  rig.run_for(0.5);
  CHECK(rig.state() != State::open);
  CHECK(rig.count(Event::close_timeout) == 0);
}

TEST_CASE("with only joint_limit latched, open brings the fingers back and clear then works") {
  sim::Sdh2ServerConfig firmware;
  firmware.identity.min_angles_deg = {0, -10, -90, -90, -90, -10, -90};
  DaemonConfig config;
  config.core.params.open_pose = FingerJoints{deg_to_rad(-5.0), deg_to_rad(25.0)};
  ControlRig rig("wood_cylinder", config, firmware);
  REQUIRE(rig.run_until(20.0, [&] { return rig.control->faults().has(Fault::joint_limit); }));
  REQUIRE(rig.request(Verb::open).ok);
  REQUIRE(rig.run_until(10.0, [&] { return rig.state() == State::init; }));
  CHECK(rig.request(Verb::clear).ok);
  CHECK(rig.control->faults().empty());
}

TEST_CASE("on a slow joint link a turn step ends after the hand has carried it out, not before it began") {
  // Each request answered after 50 ms: a turn's `p`, and then its `m`, reach the hand 0.05–0.1 s
  // after the core set the targets, and `m`'s reply comes 0.1 s after them, near settle_time_s.
  // Timed from the targets, each step "settled" on fingers that had not begun to move: the object
  // had not turned when the next step was planned. The presses wait until the cylinder has
  // stopped rolling into the grasp (up to 11 s after the close: see the creep test below), or
  // its roll would be taken for the step's.
  sim::Sdh2ServerConfig firmware;
  firmware.reply_latency_s = 0.05;
  ControlRig rig("wood_cylinder", {}, firmware);
  grasp(rig);
  rig.run_for(12.0);
  const double step_deg = rad_to_deg(rig.config.core.params.turn_step_rad);
  const auto angle_deg = [&] { return rad_to_deg(rig.simulator.truth().object_angle_rad); };
  const auto moves = [&] { return rig.count(Event::move_done) + rig.count(Event::move_timeout); };
  for (int press = 0; press < 4; ++press) {
    const double before_deg = angle_deg();
    const int moves_before = moves();
    REQUIRE(rig.request(Verb::ccw).ok);
    REQUIRE(rig.run_until(5.0, [&] { return moves() > moves_before; }));
    INFO("press " << press);
    CHECK(rig.count(Event::move_timeout) == 0);
    CHECK(angle_deg() - before_deg > 0.5 * step_deg);
  }
  CHECK_FALSE(rig.dropped());
}

TEST_CASE("each turn step's stages in the telemetry follow one another, as the hand carried it out") {
  ControlRig rig("wood_cylinder");
  grasp(rig);
  rig.run_for(1.0);
  const double tick_s = 1.0 / rig.config.loop_rate_hz;
  for (int press = 0; press < 3; ++press) {
    INFO("press " << press);
    const std::uint64_t step = rig.telemetry().pace.step;
    const std::uint64_t moves = rig.sdh2_server.counters().moves;
    REQUIRE(rig.request(Verb::ccw).ok);
    REQUIRE(turns_done(rig, 5.0));
    const StepPace& pace = rig.telemetry().pace;
    CHECK(pace.step == step + 1);
    REQUIRE_FALSE(pace.refused);
    CHECK(rig.sdh2_server.counters().moves == moves + 1);  // the one `m` that carried the step out
    CHECK(pace.planned_s >= pace.taken_s);
    CHECK(pace.sent_s >= pace.planned_s);
    // `p` and `m`, each answered after the emulator's latency.
    CHECK(pace.answered_s - pace.sent_s >= 2 * 0.004);
    CHECK(pace.move_end_s > pace.answered_s);
    CHECK(pace.move_end_s - pace.answered_s < 0.5);
    CHECK(pace.frame_s >= pace.move_end_s);
    CHECK(pace.frame_s - pace.move_end_s < 0.1);  // 30 frames a second
    // Over when the hand's move is and a second frame agrees with the first since (33 ms later), not
    // after the settle window.
    CHECK(pace.ready_s >= pace.frame_s + 0.02);
    CHECK(pace.ready_s < pace.answered_s + rig.config.core.params.settle_time_s);
    CHECK(pace.ready_s == Approx(rig.telemetry().time_s).margin(tick_s));
  }
}

TEST_CASE("the joint link exchanges as fast as the hand answers, and a step's targets leave at once") {
  // The emulator answers 4 ms after a request arrives, on its 1 ms ticks: with each request sent
  // as soon as the reply before it has come (the link served every millisecond between ticks), an
  // exchange takes 5–6 ms, near the ~160 a second Schunk measured on CAN. One request a tick,
  // or one every other tick, as before, gave 100 or 50.
  ControlRig rig("wood_block");
  grasp(rig);
  rig.run_for(1.0);
  const std::uint64_t before = rig.control->joint_link().counters().exchanges;
  const std::uint64_t served_before = rig.sdh2_server.counters().requests;
  rig.run_for(2.0);
  const double per_s = static_cast<double>(rig.control->joint_link().counters().exchanges - before) / 2.0;
  CHECK(per_s >= 150.0);
  CHECK(rig.telemetry().joint_exchanges_per_s >= 150.0);
  // Every request the hand received was answered and taken: one at a time, none given up.
  CHECK(rig.sdh2_server.counters().requests - served_before == Approx(2.0 * per_s).margin(1.0));
  CHECK(rig.control->joint_link().counters().failed_requests == 0);
  CHECK(rig.control->joint_link().exchange().counters().timeouts == 0);

  for (int press = 0; press < 3; ++press) {
    INFO("press " << press);
    REQUIRE(rig.request(press % 2 == 0 ? Verb::ccw : Verb::cw).ok);
    REQUIRE(turns_done(rig, 5.0));
    const StepPace& pace = rig.telemetry().pace;
    REQUIRE_FALSE(pace.refused);
    // The `p` leaves in the tick that planned it, behind at most the one request on the line.
    CHECK(pace.sent_s - pace.planned_s <= 0.0065);
    // `p` and `m` back to back.
    CHECK(pace.answered_s - pace.sent_s <= 0.0135);
  }
}

TEST_CASE("a firmware that answers m with an absurd duration is counted and does not hold motion back") {
  // Believed, M=100000 would keep every later target from going out: closing would stall, and
  // neither a turn nor open would reach the hand.
  sim::Sdh2ServerConfig firmware;
  firmware.reported_move_duration_s = 1e5;
  ControlRig rig("wood_block", {}, firmware);
  grasp(rig);
  const double grasped_deg = rig.telemetry().orientation_deg;
  REQUIRE(rig.request(Verb::ccw, 4).ok);
  REQUIRE(turns_done(rig, 10.0));
  CHECK(rig.count(Event::move_done) >= 3);
  CHECK(rig.telemetry().orientation_deg - grasped_deg > 0.5);
  CHECK(rig.control->joint_link().counters().implausible_durations > 0);
  CHECK(rig.telemetry().faults.empty());
  CHECK_FALSE(rig.dropped());
  REQUIRE(rig.request(Verb::open).ok);
  CHECK(rig.run_until(10.0, [&] { return rig.state() == State::init; }));
}

TEST_CASE(
    "every shipped object grasped by the daemon and held 10 s stays put: the emulator's friction does not creep") {
  // Held well inside the friction cone, an object must not move. With MuJoCo's impratio at 10
  // the wood cylinder rolled down one pad and slid on the other, 2.7° and 0.8 mm in 10 s, where
  // the daemon grasps it (on the pads' arcs); the estimate, which assumes no slip, cannot see
  // that, and every later figure inherits it.
  for (const char* name :
       {"wood_cylinder", "plastic_cylinder", "plastic_ellipse", "cardboard_box", "wood_block", "wood_prism"}) {
    CAPTURE(name);
    ControlRig rig(name);
    grasp(rig);
    // In the carry grip (or as near it as max_squeeze_mm lets the targets press: the plastic
    // cylinder gives 4.5 N there), once the contacts have settled: the wood cylinder, grasped near
    // the pads' joint ends, rolls into the grasp at about 0.25°/s after the grip changed and then
    // stays (measured; the estimate does not see it, the truth does). With the joint link's
    // targets reaching the hand within a few milliseconds the close overshoots less, the grip
    // starts at the carry band's bottom (5.9 mm of squeeze, 6.0 N, where it was 6 mm and 6.2 N),
    // and the cylinder rolled 2.3° in 11 s before it stayed (1.8° in 8 s before).
    const ManipulationParams& p = rig.config.core.params;
    REQUIRE(rig.run_until(10.0, [&] {
      return rig.telemetry().grasp_force_n > p.carry_force_n || rig.telemetry().squeeze_mm >= p.max_squeeze_mm;
    }));
    rig.run_for(12.0);
    const sim::GroundTruth held = rig.simulator.truth();
    rig.run_for(10.0);
    const sim::GroundTruth later = rig.simulator.truth();
    CHECK(std::abs(rad_to_deg(later.object_angle_rad - held.object_angle_rad)) < 0.2);
    CHECK(std::hypot(later.object_x_mm - held.object_x_mm, later.object_z_mm - held.object_z_mm) < 0.1);
    CHECK_FALSE(later.dropped);
  }
}

namespace {

/// A hand as it may come out of a power cycle: axes unpowered, the base at 60°, 30° from the
/// opposed posture (1.5 s at the daemon's 20°/s). The emulator's SDH2 counts every request that
/// moves the hand or could.
struct PowerCycledHand {
  sim::Sdh2ServerConfig firmware;
  sim::SimConfig sim_config;
  PowerCycledHand() {
    firmware.initially_powered = false;
    sim_config.start_rad[kBaseRotationAxis] = deg_to_rad(60.0);
  }
};

double base_deg(const lockstep::LockstepRig& rig) {
  return (*rig.control->joint_link().angles_deg())[kBaseRotationAxis];
}

}  // namespace

TEST_CASE("bring-up reads the hand and moves nothing, the first close powers it, turns the base and grasps") {
  const PowerCycledHand hand;
  lockstep::LockstepRig rig(scenario("wood_cylinder"), DaemonConfig{}, hand.firmware, hand.sim_config);
  REQUIRE(rig.run_until(20.0, [&] { return rig.control->ready(); }));
  rig.run_for(5.0);
  const sim::Sdh2ServerCounters& received = rig.sdh2_server.counters();
  CHECK(received.requests > 100);  // reading all along
  CHECK(received.motion_requests() == 0);
  CHECK(rig.control->joint_link().axes() == AxesState::off);
  CHECK(rig.telemetry().axes == AxesState::off);
  CHECK(rig.state() == State::init);

  const std::optional<OperatorReply> close = rig.request(Verb::close);
  REQUIRE(close);
  CHECK(close->ok);
  CHECK(close->axes_first);
  REQUIRE(rig.run_until(5.0, [&] { return rig.control->joint_link().axes() == AxesState::ready; }));
  CHECK(received.power_writes == 1);
  CHECK(received.move_requests == 1);  // the base's move
  CHECK(base_deg(rig) == Approx(kOpposedBaseRotationDeg).margin(1.0));
  REQUIRE(rig.run_until(20.0, [&] { return rig.state() == State::grasp; }));
  CHECK(received.target_writes >= 2);
  CHECK_FALSE(rig.dropped());
}

TEST_CASE("the first close is answered at once, while the base still turns, and says what comes first") {
  const PowerCycledHand hand;
  lockstep::LockstepRig rig(scenario("wood_cylinder"), DaemonConfig{}, hand.firmware, hand.sim_config);
  REQUIRE(rig.run_until(20.0, [&] { return rig.control->ready(); }));

  // Within a few ticks, long before the base's 1.5 s, and far within a client's timeout.
  const std::optional<OperatorReply> close = rig.request(Verb::close, 1, 0.05);
  REQUIRE(close);
  CHECK(close->ok);
  CHECK(close->axes_first);
  CHECK(operator_reply(*close) == "ok close axes=powering\n");
  CHECK(rig.telemetry().axes == AxesState::powering);
  CHECK(rig.telemetry().after_axes == Command::close);
  CHECK(base_deg(rig) == Approx(60.0).margin(1.0));

  rig.run_for(0.8);  // the base on its way, the close still waiting for it
  CHECK(base_deg(rig) > 62.0);
  CHECK(base_deg(rig) < kOpposedBaseRotationDeg - 2.0);
  CHECK(rig.telemetry().axes == AxesState::powering);
  CHECK(rig.telemetry().after_axes == Command::close);
  CHECK(rig.state() == State::init);
  CHECK(rig.control->joint_link().counters().target_writes == 0);  // no finger has been sent a target
  const std::optional<OperatorReply> turn_meanwhile = rig.request(Verb::cw, 2);
  REQUIRE(turn_meanwhile);  // requests behind it are answered as usual
  CHECK(turn_meanwhile->refusal == Refusal::not_grasped);

  REQUIRE(rig.run_until(20.0, [&] { return rig.state() == State::grasp; }));
  CHECK(rig.telemetry().after_axes == Command::none);
  CHECK(base_deg(rig) == Approx(kOpposedBaseRotationDeg).margin(1.0));
  CHECK_FALSE(rig.dropped());
}

TEST_CASE("a stop while the axes are prepared drops the close: the base's turn finishes, the fingers stay") {
  const PowerCycledHand hand;
  lockstep::LockstepRig rig(scenario("wood_cylinder"), DaemonConfig{}, hand.firmware, hand.sim_config);
  REQUIRE(rig.run_until(20.0, [&] { return rig.control->ready(); }));
  REQUIRE(rig.request(Verb::close));
  rig.run_for(0.3);
  const std::optional<OperatorReply> stop = rig.request(Verb::stop);
  REQUIRE(stop);
  CHECK(stop->ok);
  CHECK(rig.telemetry().after_axes == Command::none);
  REQUIRE(rig.run_until(5.0, [&] { return rig.control->joint_link().axes() == AxesState::ready; }));
  rig.run_for(3.0);
  CHECK(rig.state() == State::init);
  CHECK(rig.control->joint_link().counters().target_writes == 0);
  CHECK(rig.sdh2_server.counters().move_requests == 1);  // the base's, nothing after it

  // The next close finds the axes ready and goes straight to the core.
  const std::optional<OperatorReply> close = rig.request(Verb::close);
  REQUIRE(close);
  CHECK(close->ok);
  CHECK_FALSE(close->axes_first);
  REQUIRE(rig.run_until(20.0, [&] { return rig.state() == State::grasp; }));
  CHECK_FALSE(rig.dropped());
}

TEST_CASE("an open while the axes are prepared takes the close's place") {
  const PowerCycledHand hand;
  lockstep::LockstepRig rig(scenario("wood_cylinder"), DaemonConfig{}, hand.firmware, hand.sim_config);
  REQUIRE(rig.run_until(20.0, [&] { return rig.control->ready(); }));
  REQUIRE(rig.request(Verb::close));
  rig.run_for(0.3);
  const std::optional<OperatorReply> open = rig.request(Verb::open);
  REQUIRE(open);
  CHECK(open->ok);
  CHECK(open->axes_first);
  CHECK(rig.telemetry().after_axes == Command::open);
  REQUIRE(rig.run_until(5.0, [&] { return rig.telemetry().after_axes == Command::none; }));
  CHECK(rig.control->joint_link().axes() == AxesState::ready);
  CHECK(rig.state() == State::open);
  rig.run_for(3.0);
  CHECK(rig.count(Event::grasped) == 0);
}

TEST_CASE("a hand found powered and opposed is left as it is until an operator's command") {
  // The emulator's default: powered, the base at 90°, as a hand the previous daemon worked with.
  ControlRig rig("wood_cylinder");
  REQUIRE(rig.run_until(20.0, [&] { return rig.control->ready(); }));
  rig.run_for(5.0);
  CHECK(rig.sdh2_server.counters().motion_requests() == 0);
  CHECK(rig.control->joint_link().axes() == AxesState::ready);
  grasp(rig);
  CHECK(rig.sdh2_server.counters().power_writes == 0);  // nothing to power: already on
  CHECK(rig.sdh2_server.counters().move_requests >= 1);
}

TEST_CASE("a fault while the axes are prepared latches as any other and drops the close: nothing follows") {
  sim::Sdh2ServerConfig firmware;
  firmware.initially_powered = false;
  ControlRig rig("wood_cylinder", DaemonConfig{}, firmware);
  REQUIRE(rig.run_until(20.0, [&] { return rig.control->ready(); }));
  const OperatorReply close = rig.request(Verb::close);
  CHECK(close.ok);  // answered before the power-on, which the fault then interrupts
  CHECK(close.axes_first);
  rig.joints_bus_off = true;  // the controller goes off the bus just as the axes are powered
  rig.run_for(0.1);
  CHECK(rig.telemetry().faults.has(Fault::bus_off));
  CHECK(rig.telemetry().after_axes == Command::none);
  CHECK(rig.telemetry().axes == AxesState::off);
  const std::uint64_t moves = rig.sdh2_server.counters().move_requests;
  rig.run_for(2.0);
  CHECK(rig.sdh2_server.counters().move_requests == moves);
  CHECK(rig.sdh2_server.counters().target_writes == 0);
  CHECK(rig.state() == State::init);

  // While it is latched a close is refused; once cleared, nothing the first close asked for runs.
  CHECK(rig.request(Verb::close).error == CommandError::faulted);
  rig.joints_bus_off = false;
  REQUIRE(rig.request(Verb::clear).ok);
  rig.run_for(2.0);
  CHECK(rig.sdh2_server.counters().motion_requests() == rig.sdh2_server.counters().power_writes);
  CHECK(rig.telemetry().axes == AxesState::off);
  CHECK(rig.state() == State::init);
}
