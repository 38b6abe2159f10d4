// SPDX-License-Identifier: Apache-2.0
// The servers and the fault decorator never touch the heap once constructed: counted over a
// bring-up and session of each protocol, with faults, refusals and pushed frames.
#include "allocation_counter.hpp"

#include "sdh/link/dsacon_client.hpp"
#include "sdh/link/memory_channel.hpp"
#include "sdh/link/sdh2_exchange.hpp"
#include "sdh/sim/dsacon_server.hpp"
#include "sdh/sim/fault_channel.hpp"
#include "sdh/sim/sdh2_server.hpp"

#include "fake_plants.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <optional>

using namespace sdh::sim;
using sdh::link::MemoryPipe;
using namespace sdh::sdh2;

TEST_CASE("sdh2 server and fault channel make no allocation while serving") {
  MemoryPipe pipe;
  FaultConfig faults;
  faults.outgoing.drop = 0.002;
  faults.incoming.corrupt = 0.002;
  faults.outgoing.delay = 0.001;
  FaultChannel faulty(pipe.hand(), faults);
  sim_test::FakeJointPlant plant;
  Sdh2Server server(plant);
  ExchangeConfig config;
  config.drain_s = 0.02;
  config.binary_timeout_s = 0.02;
  Exchange exchange(config);
  const std::array<double, 7> targets{90, 10, -10, 0, 0, 10, -10};
  const std::array<double, 7> too_far{90, 95, 0, 0, 0, 0, 0};
  const std::array<Request, 10> requests{
      ascii_read_request(Command::ver, 0),          ascii_read_request(Command::vlim, 1),
      ascii_read_request(Command::temp, 2),         ascii_axis_write_request(Command::p, 3, 12.5, 3),
      ascii_read_request(Command::grip, 4),         binary_write_request(Command::p, targets, 5),
      binary_read_request(Command::m, 6),           binary_read_request(Command::pos, 7),
      binary_write_request(Command::p, too_far, 8), binary_read_request(Command::state, 9)};
  std::size_t results = 0;
  double now_s = 0.0;

  sdh::test::start_counting_allocations();
  exchange.request_resync();
  for (int round = 0; round < 20; ++round) {
    for (const Request& request : requests) {
      exchange.submit(request);
      // Up to 3 s a request: an ASCII one refused, asked once more and its reply lost waits out
      // its 1 s timeout before the last attempt.
      for (int tick = 0; tick < 3000; ++tick, now_s += 0.001) {
        faulty.set_time(now_s);
        faulty.service();
        server.poll(now_s, faulty);
        faulty.service();
        if (exchange.poll(now_s, pipe.host())) {
          ++results;
          break;
        }
      }
    }
  }
  const std::size_t allocations = sdh::test::stop_counting_allocations();
  CHECK(allocations == 0);
  CHECK(results == 200);
  CHECK(server.counters().requests >= 200);
}

TEST_CASE("dsacon server makes no allocation while booting, answering and pushing") {
  MemoryPipe pipe;
  sim_test::FakeTactilePlant plant;
  DsaconServerConfig config;
  config.boot_delay_s = 0.5;
  config.frame_drop_probability = 0.1;
  DsaconServer server(plant, config);
  sdh::dsacon::ClientConfig client_config;
  client_config.stop_reply_timeout_s = 0.3;
  client_config.flush_s = 0.1;
  sdh::dsacon::Client client(client_config);

  sdh::test::start_counting_allocations();
  for (double now_s = 0.0; now_s < 3.0; now_s += 0.001) {
    plant.texels[static_cast<std::size_t>(now_s * 100) % kTexelCount] = 3000;
    server.poll(now_s, pipe.hand());
    client.poll(now_s, pipe.host());
  }
  const std::size_t allocations = sdh::test::stop_counting_allocations();
  CHECK(allocations == 0);
  CHECK(client.state() == sdh::dsacon::ClientState::streaming);
  CHECK(server.counters().frames_sent > 30);
}
