// SPDX-License-Identifier: Apache-2.0
// The real-time thread allocates nothing on the heap while it runs against a live emulated hand:
// sdh-sim as its own process on TCP loopback, the daemon's ControlThread on the wall clock, and the
// operator's requests pushed into its queue. Counting covers the whole process during the window,
// so the test's own thread only sleeps and reads lock-free queues there (no Catch assertions
// inside the window: they allocate).
#include "allocation_counter.hpp"
#include "child_process.hpp"
#include "control_thread.hpp"
#include "hand_transport.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <cstdio>
#include <memory>
#include <regex>
#include <string>
#include <thread>

using namespace sdh;
using namespace sdh::daemon;

namespace {

/// Pops telemetry until `done(record)` or `timeout_s`; allocation-free.
template <class Done>
bool wait_for(ControlQueues& queues, double timeout_s, Done&& done) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    while (const auto t = queues.telemetry.try_pop()) {
      if (done(*t)) return true;
    }
    while (queues.replies.try_pop()) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

}  // namespace

TEST_CASE("the control thread makes no heap allocation in a live session with sdh-sim") {
  char pattern[] = "/tmp/sdh-live-alloc-XXXXXX";
  const std::string dir = mkdtemp(pattern);
  sdh::test::ChildOptions options;
  options.stdout_path = dir + "/sim.out";
  options.stderr_path = dir + "/sim.err";
  sdh::test::ChildProcess sim({SDH_SIM_PROGRAM, "--scenario", SDH_SIM_SCENARIO, "--tcp", "--sdh2-port", "0",
                               "--tactile-port", "0", "--tactile-boot-s", "0.3"},
                              options);
  std::smatch ports;
  const std::regex ports_line("sdh2 port ([0-9]+), tactile port ([0-9]+)");
  std::string out;
  for (int i = 0; i < 200 && !std::regex_search(out, ports, ports_line); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    out = sdh::test::read_file(options.stdout_path);
  }
  REQUIRE(std::regex_search(out, ports, ports_line));

  DaemonConfig config;
  config.realtime.mode = rt::RealtimeMode::ignore;
  // A shared test machine is not real-time: staleness limits wider than a hand's defaults, so
  // that a late tactile frame does not latch a fault and stop the session this test counts.
  config.joint_link_timeout_s = 2.0;
  config.tactile_stale_s = 1.5;
  config.core.params.max_input_age_s = 1.5;
  for (auto [link, port] : {std::pair{&config.joints, ports[1]}, std::pair{&config.tactile, ports[2]}}) {
    link->transport = Transport::tcp;
    link->host = "127.0.0.1";
    link->port = static_cast<std::uint16_t>(std::stoi(port));
  }
  auto joints = HandTransport::open(config.joints, "joint link");
  auto tactile = HandTransport::open(config.tactile, "tactile link");
  REQUIRE(joints.transport);
  REQUIRE(tactile.transport);
  auto queues = std::make_unique<ControlQueues>();
  auto tick = std::make_unique<ControlTick>(config, *queues);
  ControlThread control(config, *tick, *joints.transport, *tactile.transport);
  REQUIRE(control.start().ok);
  REQUIRE(wait_for(*queues, 30.0, [](const Telemetry& t) {
    return t.joint_link == LinkPhase::up && t.tactile_link == LinkPhase::up;
  }));

  sdh::test::start_counting_allocations();
  const std::uint64_t heartbeat_before = control.heartbeat();
  const bool close_taken = queues->requests.try_push(OperatorRequest{1, Verb::close, 1});
  const bool grasped = wait_for(*queues, 20.0, [](const Telemetry& t) { return t.state == State::grasp; });
  const bool turn_taken = queues->requests.try_push(OperatorRequest{2, Verb::ccw, 3});
  const bool turned = wait_for(*queues, 10.0, [](const Telemetry& t) { return t.event == Event::move_done; });
  wait_for(*queues, 1.0, [](const Telemetry&) { return false; });
  const std::uint64_t ticks = control.heartbeat() - heartbeat_before;
  const std::size_t allocations = sdh::test::stop_counting_allocations();

  control.stop();
  CHECK(close_taken);
  CHECK(grasped);
  CHECK(turn_taken);
  CHECK(turned);
  CHECK(ticks > 100);
  CHECK(allocations == 0);
  std::remove(options.stdout_path.c_str());
  std::remove(options.stderr_path.c_str());
  std::remove(dir.c_str());
}
