// SPDX-License-Identifier: Apache-2.0
// The host's own protocol code, sdh2::Exchange and dsacon::Client, against the servers on a
// MemoryPipe with fake plants: the bring-up Schunk's library does, then a session.
#include "sdh/link/memory_channel.hpp"

#include "fake_plants.hpp"
#include "session.hpp"

#include <catch2/catch.hpp>

using namespace sdh::sim;
using sdh::link::MemoryPipe;
using sim_test::FakeJointPlant;
using sim_test::FakeTactilePlant;

TEST_CASE("host exchange brings up the sdh2 server and runs a session of moves and reads") {
  MemoryPipe pipe;
  FakeJointPlant plant;
  Sdh2Server server(plant);
  sdh::sdh2::Exchange exchange;
  double now_s = 0.0;
  sim_test::sdh2_bring_up_and_session(exchange, pipe.host(), plant, now_s, 0.001,
                                      [&](double t) { server.poll(t, pipe.hand()); });
  CHECK(exchange.counters().retries == 1);  // the refused target, asked once more
  CHECK(exchange.counters().unexpected_replies == 0);
  // Binary cycles at the server's latency: well above the ~160 per second Schunk measured.
  CHECK(server.counters().requests == 4 + 5 * 4 + 2);
}

TEST_CASE("host client brings up the dsacon server through its boot and streams frames") {
  MemoryPipe pipe;
  FakeTactilePlant plant;
  DsaconServerConfig config;  // the real boot delay of 8 s, on a simulated clock
  DsaconServer server(plant, config);
  sdh::dsacon::Client client;
  double now_s = 0.0;
  sim_test::dsacon_bring_up(client, plant, now_s, 0.002, 20.0, [&](double t) {
    server.poll(t, pipe.hand());
    client.poll(t, pipe.host());
  });
  CHECK(now_s > 8.0);
  CHECK(server.counters().ignored_booting >= 1);
  CHECK(client.counters().retries >= 1);
  CHECK(client.state() == sdh::dsacon::ClientState::streaming);
}
