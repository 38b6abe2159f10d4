// SPDX-License-Identifier: Apache-2.0
#include "lockstep_rig.hpp"

#include <cstdio>
#include <cstdlib>

namespace sdh::lockstep {
namespace {

sim::DsaconServerConfig quick_boot() {
  sim::DsaconServerConfig c;
  c.boot_delay_s = 0.1;  // the real 8 s would only cost simulated time
  return c;
}

}  // namespace

LockstepRig::LockstepRig(const sim::Scenario& scenario, daemon::DaemonConfig daemon_config,
                         const sim::Sdh2ServerConfig& firmware, const sim::SimConfig& sim_config)
    : trace(std::getenv("SDH_TEST_TRACE") != nullptr),
      config(daemon_config),
      simulator(scenario, sim_config),
      joints(simulator),
      tactile(simulator, sim_config.tactile.frame_rate_hz),
      sdh2_server(joints, firmware),
      dsacon_server(tactile, quick_boot()),
      control(std::make_unique<daemon::ControlTick>(config, queues)) {}

void LockstepRig::inject_joint_faults(const sim::FaultConfig& faults) {
  joint_faults.emplace(sdh2_pipe.hand(), faults);
}

void LockstepRig::step() {
  simulator.step(kPhysicsStep_s);
  if (joint_faults) {
    // As sdh-sim serves a damaged link: the decorator serviced before the server, to take what
    // arrived, and after, to pass its replies on.
    joint_faults->set_time(now_s);
    joint_faults->service();
    if (!joints_silent) sdh2_server.poll(now_s, *joint_faults);
    joint_faults->service();
  } else if (!joints_silent) {
    sdh2_server.poll(now_s, sdh2_pipe.hand());
  }
  if (!tactile_silent) dsacon_server.poll(now_s, tactile_pipe.hand());
  const daemon::LinkIo joints_io{sdh2_pipe.host(), joints_bus_off};
  const daemon::LinkIo tactile_io{tactile_pipe.host(), false};
  if (now_s + 1e-9 >= next_tick_s) {
    if (before_tick) before_tick();
    control->run(now_s, joints_io, tactile_io);
    if (after_tick) after_tick();
    next_tick_s += 1.0 / config.loop_rate_hz;
    drain();
  } else {
    // Between ticks the joint link is served, as the control thread does every millisecond (the
    // physics step).
    if (before_service) before_service();
    control->serve_links(now_s, joints_io, tactile_io);
    if (after_service) after_service();
  }
  now_s += kPhysicsStep_s;
}

bool LockstepRig::run_until(double timeout_s, const std::function<bool()>& done) {
  const double end_s = now_s + timeout_s;
  while (now_s < end_s) {
    step();
    if (done()) return true;
  }
  return false;
}

void LockstepRig::run_for(double duration_s) {
  run_until(duration_s, [] { return false; });
}

std::optional<daemon::OperatorReply> LockstepRig::request(daemon::Verb verb, int steps, double timeout_s) {
  const std::uint64_t id = ++last_id;
  if (!queues.requests.try_push(daemon::OperatorRequest{id, verb, steps})) return std::nullopt;
  std::optional<daemon::OperatorReply> reply;
  run_until(timeout_s, [&] {
    if (last_reply && last_reply->id == id) reply = last_reply;
    return reply.has_value();
  });
  return reply;
}

void LockstepRig::drain() {
  while (auto r = queues.replies.try_pop()) last_reply = r;
  while (auto t = queues.telemetry.try_pop()) {
    ++events[static_cast<std::size_t>(t->event)];
    if (trace && t->tick % 10 == 0) print_trace(*t);
  }
  while (queues.reports.try_pop()) {
  }
}

void LockstepRig::print_trace(const daemon::Telemetry& t) const {
  std::array<char, daemon::kMaxJsonBytes> line{};
  const std::size_t n = daemon::write_json_line(t, line);
  const sim::GroundTruth& truth = simulator.truth();
  const Outputs& o = control->last_outputs();
  const auto& c = control->tactile_link().contacts();
  std::printf("P1=(%.1f,%.1f) P2=(%.1f,%.1f) along=%.1f,%.1f truth_along=%.1f,%.1f T1=(%.1f,%.1f) T2=(%.1f,%.1f) ",
              o.contact_points_mm[0].x(), o.contact_points_mm[0].y(), o.contact_points_mm[1].x(),
              o.contact_points_mm[1].y(), c[0].along_mm, c[1].along_mm, truth.pads[1].along_mm, truth.pads[3].along_mm,
              truth.pads[1].point_x_mm, truth.pads[1].point_z_mm, truth.pads[3].point_x_mm, truth.pads[3].point_z_mm);
  std::printf("truth angle_deg=%.3f x=%.2f z=%.2f forces=%.2f,%.2f proximal=%.2f,%.2f dropped=%d | %.*s",
              rad_to_deg(truth.object_angle_rad), truth.object_x_mm, truth.object_z_mm, truth.pads[1].normal_force_n,
              truth.pads[3].normal_force_n, truth.pads[0].normal_force_n, truth.pads[2].normal_force_n,
              truth.dropped ? 1 : 0, static_cast<int>(n), line.data());
}

}  // namespace sdh::lockstep
