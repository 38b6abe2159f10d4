// SPDX-License-Identifier: Apache-2.0
#pragma once
// The daemon's control tick against the whole emulator in one process and on one simulated
// clock: MuJoCo physics, both plants and both protocol servers, each link on a MemoryPipe. The
// physics runs in 1 ms steps, the control tick at the configured loop rate, as sdh-sim and
// sdh-teleopd would run live, but as fast as the CPU allows. Free of any test framework, so the
// lockstep tests and the robustness program share it.

#include "control_tick.hpp"

#include "sdh/link/memory_channel.hpp"
#include "sdh/sim/dsacon_server.hpp"
#include "sdh/sim/fault_channel.hpp"
#include "sdh/sim/scenario.hpp"
#include "sdh/sim/sdh2_server.hpp"
#include "sdh/sim/simulator.hpp"
#include "sdh/sim/simulator_joint_plant.hpp"
#include "sdh/sim/simulator_tactile_plant.hpp"

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>

namespace sdh::lockstep {

struct LockstepRig {
  static constexpr double kPhysicsStep_s = 0.001;

  /// `sim_config` is the emulator's (the hand-over fixture, the tactile frame rate, ...).
  explicit LockstepRig(const sim::Scenario& scenario, daemon::DaemonConfig daemon_config = {},
                       const sim::Sdh2ServerConfig& firmware = {}, const sim::SimConfig& sim_config = {});

  /// One physics millisecond, the servers unless silenced, and the control tick when it is due,
  /// or else the joint link's service between ticks (the physics step is kLinkServicePeriod_s).
  void step();

  /// Steps until `done()` or `timeout_s` of simulated time; returns whether done() came true.
  bool run_until(double timeout_s, const std::function<bool()>& done);
  void run_for(double duration_s);

  /// Sends a request as the socket thread would and steps until its reply arrives; nothing when
  /// the request queue is full or no reply came within `timeout_s` of simulated time.
  std::optional<daemon::OperatorReply> request(daemon::Verb verb, int steps = 1, double timeout_s = 1.0);

  State state() const { return control->core().state(); }
  const daemon::Telemetry& telemetry() const { return control->last_telemetry(); }
  bool dropped() const { return simulator.truth().dropped; }
  int count(Event event) const { return events[static_cast<std::size_t>(event)]; }

  /// What the socket thread would do with the queues: keep the newest of each.
  void drain();

  /// From now on the joint link's bytes pass a FaultChannel on the hand's side (`outgoing`: the
  /// replies, `incoming`: the requests), as sdh-sim's --corrupt-rate and the like put it there.
  void inject_joint_faults(const sim::FaultConfig& faults);

  /// SDH_TEST_TRACE=1 prints every tenth telemetry line with the ground truth, for debugging.
  void print_trace(const daemon::Telemetry& t) const;

  bool trace;
  daemon::DaemonConfig config;
  sim::Simulator simulator;
  sim::SimulatorJointPlant joints;
  sim::SimulatorTactilePlant tactile;
  sim::Sdh2Server sdh2_server;
  sim::DsaconServer dsacon_server;
  link::MemoryPipe sdh2_pipe;
  link::MemoryPipe tactile_pipe;
  daemon::ControlQueues queues;
  std::unique_ptr<daemon::ControlTick> control;
  std::optional<sim::FaultChannel> joint_faults;
  bool joints_silent = false;
  bool joints_bus_off = false;  ///< what the joint link's CAN controller reports
  bool tactile_silent = false;
  double now_s = 0.0;
  double next_tick_s = 0.0;
  std::uint64_t last_id = 0;
  std::optional<daemon::OperatorReply> last_reply;
  /// Called around each control tick (the allocation test counts there).
  std::function<void()> before_tick;
  std::function<void()> after_tick;
  /// Called around each service of the links between ticks.
  std::function<void()> before_service;
  std::function<void()> after_service;
  std::array<int, 16> events{};  ///< telemetry records seen, by event code
};

}  // namespace sdh::lockstep
