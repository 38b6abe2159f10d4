// SPDX-License-Identifier: Apache-2.0
// The host's own protocol code (sdh2::Exchange, dsacon::Client) on a MemoryPipe against the
// servers over the REAL simulator, all in lockstep on one simulated 1 kHz clock: a move the
// fingers finish, and a pinch whose pads send frames.
#include "sdh/link/memory_channel.hpp"
#include "sdh/sim/dsacon_server.hpp"
#include "sdh/sim/sdh2_server.hpp"
#include "sdh/sim/simulator_joint_plant.hpp"
#include "sdh/sim/simulator_tactile_plant.hpp"

#include "session.hpp"
#include "sim_rig.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace sdh::sim;
using sdh::link::MemoryPipe;
using sim_test::call;
using sim_test::run_until;

namespace {

constexpr double kTick_s = 0.001;

/// The physics, both plants and both servers, each end of both streams on a MemoryPipe.
struct Rig {
  explicit Rig(const std::string& scenario)
      : simulator(test::shipped(scenario)),
        joints(simulator),
        tactile(simulator, SimConfig{}.tactile.frame_rate_hz),
        sdh2_server(joints),
        dsacon_server(tactile, quick_boot()) {}

  static DsaconServerConfig quick_boot() {
    DsaconServerConfig config;
    config.boot_delay_s = 0.1;  // the real 8 s would only cost physics time here
    return config;
  }

  /// One millisecond: the physics, then both servers.
  void tick(double now_s) {
    simulator.step(kTick_s);
    sdh2_server.poll(now_s, sdh2_pipe.hand());
    dsacon_server.poll(now_s, tactile_pipe.hand());
  }

  /// Sends `p` with `targets_deg` and `m`; returns m's move duration.
  double move_to(sdh::sdh2::Exchange& exchange, const std::array<double, 7>& targets_deg, double& now_s) {
    using namespace sdh::sdh2;
    const auto step = [this](double t) { tick(t); };
    auto p = call(exchange, binary_write_request(Command::p, targets_deg, 10), now_s, kTick_s, step, sdh2_pipe.host());
    REQUIRE(p);
    REQUIRE(p->outcome == Outcome::completed);
    auto m = call(exchange, binary_read_request(Command::m, 11), now_s, kTick_s, step, sdh2_pipe.host());
    REQUIRE(m);
    REQUIRE(m->outcome == Outcome::completed);
    return m->reply.values[0];
  }

  Simulator simulator;
  SimulatorJointPlant joints;
  SimulatorTactilePlant tactile;
  Sdh2Server sdh2_server;
  DsaconServer dsacon_server;
  MemoryPipe sdh2_pipe;
  MemoryPipe tactile_pipe;
};

std::array<double, 7> to_deg(const std::array<double, kAxes>& rad) {
  std::array<double, 7> deg{};
  for (std::size_t a = 0; a < deg.size(); ++a) deg[a] = sdh::rad_to_deg(rad[a]);
  return deg;
}

}  // namespace

TEST_CASE("host exchange brings up the simulated hand and its fingers arrive at the targets") {
  using namespace sdh::sdh2;
  Rig rig("wood_block");
  Exchange exchange;
  double now_s = 0.0;
  const auto step = [&](double t) { rig.tick(t); };
  exchange.request_resync();
  auto ver = call(exchange, ascii_read_request(Command::ver, 1), now_s, kTick_s, step, rig.sdh2_pipe.host());
  REQUIRE(ver);
  CHECK(ver->reply.text_view() == "0.0.3.3");
  auto temp = call(exchange, binary_read_request(Command::temp, 2), now_s, kTick_s, step, rig.sdh2_pipe.host());
  REQUIRE(temp);
  CHECK(temp->outcome == Outcome::completed);
  CHECK(temp->reply.values[0] == Catch::Detail::Approx(38.0));

  // Opening wider than the power-on pose: away from the object, so nothing stops the fingers.
  const std::array<double, 7> targets_deg{90, -25, 35, 0, 0, -20, 30};
  const double duration_s = rig.move_to(exchange, targets_deg, now_s);
  CHECK(duration_s > 0.0);
  CHECK(duration_s < 2.0);
  const double move_end_s = now_s + duration_s;
  std::array<double, 7> pos_deg{};
  const bool arrived = run_until(now_s, kTick_s, duration_s + 2.0, step, [&] {
    auto pos = call(exchange, binary_read_request(Command::pos, 12), now_s, kTick_s, step, rig.sdh2_pipe.host());
    REQUIRE(pos);
    std::copy_n(pos->reply.values.begin(), 7, pos_deg.begin());
    for (std::size_t a = 0; a < 7; ++a) {
      if (std::abs(pos_deg[a] - targets_deg[a]) > 0.5) return false;
    }
    return true;
  });
  INFO("pos " << pos_deg[1] << " " << pos_deg[2] << " " << pos_deg[5] << " " << pos_deg[6]);
  CHECK(arrived);
  // Within 0.5° the reference may still be finishing its move; once it has, the axes are idle.
  run_until(now_s, kTick_s, duration_s, step, [&] { return now_s >= move_end_s; });
  auto state = call(exchange, binary_read_request(Command::state, 13), now_s, kTick_s, step, rig.sdh2_pipe.host());
  REQUIRE(state);
  CHECK(state->reply.values[1] == Catch::Detail::Approx(static_cast<double>(sdh::sdh2::AxisState::idle)));
  CHECK(exchange.counters().retries == 0);
}

TEST_CASE("host client streams frames that show the pads touching a shipped object") {
  Rig rig("wood_block");
  sdh::sdh2::Exchange exchange;
  sdh::dsacon::ClientConfig client_config;
  client_config.stop_reply_timeout_s = 0.2;
  client_config.flush_s = 0.1;
  sdh::dsacon::Client client(client_config);
  double now_s = 0.0;
  const auto step = [&](double t) {
    rig.tick(t);
    client.poll(t, rig.tactile_pipe.host());
  };
  REQUIRE(run_until(now_s, kTick_s, 5.0, step, [&] {
    return client.state() == sdh::dsacon::ClientState::streaming && client.latest_frame() != nullptr;
  }));
  const auto peak = [&] {
    const auto& texels = client.latest_frame()->texels;
    return *std::max_element(texels.begin(), texels.begin() + 486);
  };
  CHECK(peak() < 80);  // open fingers: noise only

  const auto pinch = test::flat_pinch(sdh::HandGeometry{}, test::shipped("wood_block").object, 1.0);
  const double duration_s = rig.move_to(exchange, to_deg(pinch), now_s);
  CHECK(run_until(now_s, kTick_s, duration_s + 1.0, step, [&] { return peak() > 500; }));
  CHECK(rig.simulator.truth().pads[1].contact);
  CHECK(rig.simulator.truth().pads[3].contact);
  // Lockstep: the physics ran for the session's clock, give or take the extra tick the helpers
  // make at the instant each exchange completes.
  CHECK(rig.simulator.time_s() == Catch::Detail::Approx(now_s).margin(0.02));
}
