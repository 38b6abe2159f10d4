#pragma once
// The daemon's control tick against the whole emulator in one process and on one simulated
// clock: MuJoCo physics, both plants and both protocol servers, each link on a MemoryPipe. The
// physics runs in 1 ms steps, the control tick at the configured loop rate, as sdh-sim and
// sdh-teleopd would run live, but as fast as the CPU allows.

#include "control_tick.hpp"

#include "sdh/link/memory_channel.hpp"
#include "sdh/sim/dsacon_server.hpp"
#include "sdh/sim/sdh2_server.hpp"
#include "sdh/sim/simulator.hpp"
#include "sdh/sim/simulator_joint_plant.hpp"
#include "sdh/sim/simulator_tactile_plant.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace daemon_test {

using namespace sdh;
using namespace sdh::daemon;

inline sim::Scenario scenario(const std::string& name) {
  return sim::load_scenario(std::string(SDH_SIM_SCENARIO_DIR) + "/" + name + ".toml");
}

struct ControlRig {
  static constexpr double kPhysicsStep_s = 0.001;

  explicit ControlRig(const std::string& scenario_name, DaemonConfig daemon_config = {},
                      const sim::Sdh2ServerConfig& firmware = {})
      : config(daemon_config),
        simulator(scenario(scenario_name)),
        joints(simulator),
        tactile(simulator, sim::SimConfig{}.tactile.frame_rate_hz),
        sdh2_server(joints, firmware),
        dsacon_server(tactile, quick_boot()),
        control(std::make_unique<ControlTick>(config, queues)) {}

  static sim::DsaconServerConfig quick_boot() {
    sim::DsaconServerConfig c;
    c.boot_delay_s = 0.1;  // the real 8 s would only cost simulated time
    return c;
  }

  /// One physics millisecond, the servers unless silenced, and the control tick when it is due.
  void step() {
    simulator.step(kPhysicsStep_s);
    if (!joints_silent) sdh2_server.poll(now_s, sdh2_pipe.hand());
    if (!tactile_silent) dsacon_server.poll(now_s, tactile_pipe.hand());
    if (now_s + 1e-9 >= next_tick_s) {
      if (before_tick) before_tick();
      control->run(now_s, LinkIo{sdh2_pipe.host(), joints_bus_off}, LinkIo{tactile_pipe.host(), false});
      if (after_tick) after_tick();
      next_tick_s += 1.0 / config.loop_rate_hz;
      drain();
    }
    now_s += kPhysicsStep_s;
  }

  /// Steps until `done()` or `timeout_s` of simulated time; returns whether done() came true.
  bool run_until(double timeout_s, const std::function<bool()>& done) {
    const double end_s = now_s + timeout_s;
    while (now_s < end_s) {
      step();
      if (done()) return true;
    }
    return false;
  }
  void run_for(double duration_s) {
    run_until(duration_s, [] { return false; });
  }

  /// Sends a request as the socket thread would, and steps until its reply arrives.
  OperatorReply request(Verb verb, int steps = 1) {
    const std::uint64_t id = ++last_id;
    REQUIRE(queues.requests.try_push(OperatorRequest{id, verb, steps}));
    std::optional<OperatorReply> reply;
    run_until(1.0, [&] {
      if (last_reply && last_reply->id == id) reply = last_reply;
      return reply.has_value();
    });
    REQUIRE(reply);
    return *reply;
  }

  State state() const { return control->core().state(); }
  const Telemetry& telemetry() const { return control->last_telemetry(); }
  bool dropped() const { return simulator.truth().dropped; }

  /// What the socket thread would do with the queues: keep the newest of each.
  void drain() {
    while (auto r = queues.replies.try_pop()) last_reply = r;
    while (auto t = queues.telemetry.try_pop()) {
      ++events[static_cast<std::size_t>(t->event)];
      if (trace && t->tick % 10 == 0) print_trace(*t);
    }
    while (queues.reports.try_pop()) {
    }
  }

  /// SDH_TEST_TRACE=1 prints every tenth telemetry line with the ground truth, for debugging.
  void print_trace(const Telemetry& t) const {
    std::array<char, kMaxJsonBytes> line{};
    const std::size_t n = write_json_line(t, line);
    const sim::GroundTruth& truth = simulator.truth();
    const Outputs& o = control->last_outputs();
    const auto& c = control->tactile_link().contacts();
    std::printf("P1=(%.1f,%.1f) P2=(%.1f,%.1f) along=%.1f,%.1f truth_along=%.1f,%.1f T1=(%.1f,%.1f) T2=(%.1f,%.1f) ", o.contact_points_mm[0].x(),
                o.contact_points_mm[0].y(), o.contact_points_mm[1].x(), o.contact_points_mm[1].y(), c[0].along_mm,
                c[1].along_mm, truth.pads[1].along_mm, truth.pads[3].along_mm, truth.pads[1].point_x_mm,
                truth.pads[1].point_z_mm, truth.pads[3].point_x_mm, truth.pads[3].point_z_mm);
    std::printf("truth angle_deg=%.3f x=%.2f z=%.2f forces=%.2f,%.2f dropped=%d | %.*s", rad_to_deg(truth.object_angle_rad),
                truth.object_x_mm, truth.object_z_mm, truth.pads[1].normal_force_n, truth.pads[3].normal_force_n,
                truth.dropped ? 1 : 0, static_cast<int>(n), line.data());
  }

  bool trace = std::getenv("SDH_TEST_TRACE") != nullptr;
  DaemonConfig config;
  sim::Simulator simulator;
  sim::SimulatorJointPlant joints;
  sim::SimulatorTactilePlant tactile;
  sim::Sdh2Server sdh2_server;
  sim::DsaconServer dsacon_server;
  link::MemoryPipe sdh2_pipe;
  link::MemoryPipe tactile_pipe;
  ControlQueues queues;
  std::unique_ptr<ControlTick> control;
  bool joints_silent = false;
  bool joints_bus_off = false;  ///< what the joint link's CAN controller reports
  bool tactile_silent = false;
  double now_s = 0.0;
  double next_tick_s = 0.0;
  std::uint64_t last_id = 0;
  std::optional<OperatorReply> last_reply;
  /// Called around each control tick (the allocation test counts there).
  std::function<void()> before_tick;
  std::function<void()> after_tick;
  std::array<int, 16> events{};  ///< telemetry records seen, by event code

  int count(Event event) const { return events[static_cast<std::size_t>(event)]; }
};

}  // namespace daemon_test
