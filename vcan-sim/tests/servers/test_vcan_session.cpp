// SPDX-License-Identifier: Apache-2.0
// The servers on the real kernel CAN stack: CanByteChannel on both ends of each stream, the
// SDH2's own IDs (0x02A/0x02B) and the tactile stream's (0x02C/0x02D), and error frames written
// onto the bus. Runs through tests/vcan/run-in-vcan, which sets SDH_VCAN_INTERFACE.
#include "sdh/link/can_byte_channel.hpp"
#include "sdh/sim/can_error_injector.hpp"

#include "fake_plants.hpp"
#include "session.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <cstdlib>
#include <thread>

using namespace sdh::sim;
using sdh::link::BusState;
using sdh::link::CanByteChannel;
using sdh::link::CanStreamIds;
using sdh::link::StreamEnd;
using sim_test::FakeJointPlant;
using sim_test::FakeTactilePlant;

namespace {

constexpr double kStep_s = 0.0005;

const char* interface_name() {
  const char* name = std::getenv("SDH_VCAN_INTERFACE");
  return name != nullptr ? name : "vcan0";
}

double clock_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

CanByteChannel open_end(CanStreamIds ids, StreamEnd end) {
  auto opened = CanByteChannel::open(interface_name(), ids, end);
  INFO(opened.error);
  REQUIRE(opened.channel);
  return std::move(*opened.channel);
}

// Each tick sleeps a step and hands the real clock to `tick`.
std::function<void(double)> paced(const std::function<void(double)>& tick) {
  return [tick](double) {
    std::this_thread::sleep_for(std::chrono::duration<double>(kStep_s));
    tick(clock_s());
  };
}

}  // namespace

TEST_CASE("vcan host exchange runs the sdh2 session against the server") {
  CanByteChannel hand = open_end(sdh::link::kSdh2CanIds, StreamEnd::hand);
  CanByteChannel host = open_end(sdh::link::kSdh2CanIds, StreamEnd::host);
  FakeJointPlant plant;
  Sdh2Server server(plant);
  sdh::sdh2::ExchangeConfig config;
  config.drain_s = 0.05;
  sdh::sdh2::Exchange exchange(config);
  double sim_s = 0.0;
  sim_test::sdh2_bring_up_and_session(exchange, host, plant, sim_s, kStep_s, paced([&](double t) {
                                        hand.service();
                                        server.poll(t, hand);
                                        hand.service();
                                        host.service();
                                      }));
  CHECK(exchange.counters().retries == 1);  // the refused target, asked once more
}

TEST_CASE("vcan dsacon client brings up the server and streams") {
  CanByteChannel hand = open_end(sdh::link::kTactileCanIds, StreamEnd::hand);
  CanByteChannel host = open_end(sdh::link::kTactileCanIds, StreamEnd::host);
  FakeTactilePlant plant;
  DsaconServerConfig server_config;
  server_config.boot_delay_s = 0.1;
  DsaconServer server(plant, server_config);
  sdh::dsacon::ClientConfig client_config;
  client_config.stop_reply_timeout_s = 0.2;
  client_config.flush_s = 0.1;
  sdh::dsacon::Client client(client_config);
  double sim_s = 0.0;
  sim_test::dsacon_bring_up(client, plant, sim_s, kStep_s, 5.0, paced([&](double t) {
                              hand.service();
                              server.poll(t, hand);
                              hand.service();
                              host.service();
                              client.poll(t, host);
                              host.service();
                            }));
}

TEST_CASE("vcan error frames from the injector move the host's bus state") {
  CanByteChannel host = open_end(sdh::link::kSdh2CanIds, StreamEnd::host);
  auto opened = CanErrorInjector::open(interface_name());
  INFO(opened.error);
  REQUIRE(opened.injector);
  CanErrorInjector& bus = *opened.injector;
  const auto state_after = [&](CanErrorKind kind) {
    REQUIRE(bus.inject(kind));
    for (int i = 0; i < 50; ++i) {
      host.service();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return host.socket().bus_state();
  };
  CHECK(host.socket().bus_state() == BusState::error_active);
  CHECK(state_after(CanErrorKind::warning) == BusState::error_warning);
  CHECK(state_after(CanErrorKind::passive) == BusState::error_passive);
  CHECK(state_after(CanErrorKind::active) == BusState::error_active);
  CHECK(state_after(CanErrorKind::bus_off) == BusState::bus_off);
  CHECK_FALSE(host.connected());
  CHECK(state_after(CanErrorKind::restarted) == BusState::error_active);
  CHECK(host.connected());
  CHECK(bus.counters().sent == 5);
}
