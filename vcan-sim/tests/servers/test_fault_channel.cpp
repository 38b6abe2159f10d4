// SPDX-License-Identifier: Apache-2.0
// Each fault of the FaultChannel does what it names, and the host's Exchange recovers from
// dropped and corrupted bytes on the way to and from the SDH2 server.
#include "sdh/sim/fault_channel.hpp"

#include "sdh/link/dsacon_client.hpp"
#include "sdh/link/memory_channel.hpp"
#include "sdh/link/sdh2_exchange.hpp"
#include "sdh/sim/dsacon_server.hpp"
#include "sdh/sim/sdh2_server.hpp"

#include "bytes.hpp"
#include "fake_plants.hpp"

#include <catch2/catch.hpp>

#include <optional>

using namespace sdh::sim;
using namespace sdh::test;
using sdh::link::MemoryPipe;
using sim_test::FakeJointPlant;

namespace {

// The hand's end wrapped in faults; the test writes as the hand and reads as the host.
struct Rig {
  MemoryPipe pipe;
  FaultChannel faulty;
  double now_s = 0.0;

  explicit Rig(const FaultConfig& config) : faulty(pipe.hand(), config) {}

  Bytes hand_sends(const Bytes& bytes, double duration_s = 0.01) {
    faulty.set_time(now_s);
    REQUIRE(faulty.send(bytes) == bytes.size());
    return run(duration_s);
  }
  Bytes run(double duration_s) {
    Bytes out;
    for (const double end_s = now_s + duration_s; now_s < end_s; now_s += 0.001) {
      faulty.set_time(now_s);
      faulty.service();
      std::array<std::uint8_t, 4096> chunk{};
      while (const std::size_t n = pipe.host().receive(chunk)) out.insert(out.end(), chunk.begin(), chunk.begin() + n);
    }
    return out;
  }
};

Bytes counting_bytes(std::size_t n) {
  Bytes out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<std::uint8_t>(i);
  return out;
}

}  // namespace

TEST_CASE("fault channel without faults passes every byte both ways") {
  Rig rig(FaultConfig{});
  const Bytes bytes = counting_bytes(1000);
  CHECK(rig.hand_sends(bytes) == bytes);
  REQUIRE(rig.pipe.host().send(bytes) == bytes.size());
  rig.run(0.002);
  std::array<std::uint8_t, 2048> got{};
  CHECK(Bytes(got.begin(), got.begin() + rig.faulty.receive(got)) == bytes);
}

TEST_CASE("fault channel drops bytes at the rate asked") {
  FaultConfig config;
  config.outgoing.drop = 0.2;
  Rig rig(config);
  const std::size_t received = rig.hand_sends(counting_bytes(2000)).size();
  CHECK(received > 1500);
  CHECK(received < 1700);
  CHECK(rig.faulty.counters().dropped == 2000 - received);
}

TEST_CASE("fault channel duplicates and corrupts bytes") {
  FaultConfig duplicate;
  duplicate.outgoing.duplicate = 1.0;
  CHECK(Rig(duplicate).hand_sends(hex("01 02 03")) == hex("01 01 02 02 03 03"));

  FaultConfig corrupt;
  corrupt.outgoing.corrupt = 1.0;
  const Bytes bytes = counting_bytes(256);
  const Bytes got = Rig(corrupt).hand_sends(bytes);
  REQUIRE(got.size() == bytes.size());
  for (std::size_t i = 0; i < got.size(); ++i) CHECK(got[i] != bytes[i]);
}

TEST_CASE("fault channel damages the incoming direction on its own") {
  FaultConfig config;
  config.incoming.drop = 1.0;
  Rig rig(config);
  CHECK(rig.hand_sends(hex("01 02 03")) == hex("01 02 03"));
  REQUIRE(rig.pipe.host().send(hex("04 05 06")) == 3);
  rig.run(0.002);
  std::array<std::uint8_t, 16> got{};
  CHECK(rig.faulty.receive(got) == 0);
  CHECK(rig.faulty.counters().dropped == 3);
}

TEST_CASE("fault channel delay stalls the stream and keeps its order") {
  FaultConfig config;
  config.outgoing.delay = 1.0;
  config.outgoing.delay_s = 0.05;
  Rig rig(config);
  CHECK(rig.hand_sends(hex("01 02 03"), 0.045).empty());
  CHECK(rig.run(0.01) == hex("01 02 03"));
}

TEST_CASE("fault channel silence window carries nothing either way and then recovers") {
  FaultConfig config;
  config.silence = {0.1, 0.2};
  Rig rig(config);
  rig.run(0.1);
  CHECK(rig.hand_sends(hex("01 02 03")).empty());
  REQUIRE(rig.pipe.host().send(hex("04")) == 1);
  rig.run(0.002);
  std::array<std::uint8_t, 16> got{};
  CHECK(rig.faulty.receive(got) == 0);
  rig.run(0.1);
  CHECK(rig.hand_sends(hex("07 08")) == hex("07 08"));
}

TEST_CASE("fault channel rates switched off pass every byte, switched on damage again") {
  FaultConfig config;
  config.outgoing.drop = 1.0;
  Rig rig(config);
  CHECK(rig.hand_sends(hex("01 02 03")).empty());
  rig.faulty.set_rates_active(false);
  CHECK(rig.hand_sends(hex("04 05")) == hex("04 05"));
  rig.faulty.set_rates_active(true);
  CHECK(rig.hand_sends(hex("06")).empty());
}

TEST_CASE("fault channel silence set while running acts from then on") {
  Rig rig(FaultConfig{});
  rig.run(0.05);
  rig.faulty.set_silence({rig.now_s, 1e9});
  CHECK(rig.hand_sends(hex("01 02")).empty());
  rig.faulty.set_silence({rig.faulty.silence().start_s, rig.now_s});
  CHECK(rig.hand_sends(hex("03")) == hex("03"));
}

TEST_CASE("host exchange recovers from dropped and corrupted bytes both ways") {
  for (const bool corrupt : {false, true}) {
    FaultConfig config;
    FaultRates& replies = config.outgoing;
    FaultRates& requests = config.incoming;
    (corrupt ? replies.corrupt : replies.drop) = 0.003;
    (corrupt ? requests.corrupt : requests.drop) = 0.01;
    config.seed = corrupt ? 11 : 12;
    MemoryPipe pipe;
    FaultChannel faulty(pipe.hand(), config);
    FakeJointPlant plant;
    Sdh2Server server(plant);
    sdh::sdh2::ExchangeConfig exchange_config;
    exchange_config.binary_timeout_s = 0.02;
    exchange_config.drain_s = 0.02;
    sdh::sdh2::Exchange exchange(exchange_config);
    double now_s = 0.0;
    int completed = 0;
    int failed = 0;
    for (std::uint32_t i = 0; i < 300; ++i) {
      REQUIRE(exchange.submit(sdh::sdh2::binary_read_request(sdh::sdh2::Command::pos, i)));
      std::optional<sdh::sdh2::Result> result;
      for (int tick = 0; tick < 2000 && !result; ++tick, now_s += 0.001) {
        faulty.set_time(now_s);
        faulty.service();
        server.poll(now_s, faulty);
        faulty.service();
        result = exchange.poll(now_s, pipe.host());
      }
      REQUIRE(result);
      (result->outcome == sdh::sdh2::Outcome::completed ? completed : failed) += 1;
    }
    INFO("corrupt " << corrupt);
    CHECK(faulty.counters().dropped + faulty.counters().corrupted > 20);
    CHECK(exchange.counters().retries > 5);
    CHECK(exchange.counters().resyncs > 5);
    CHECK(completed == 300);
    CHECK(failed == 0);
  }
}

TEST_CASE("host dsacon client streams through corrupted frames and drops the damaged ones") {
  MemoryPipe pipe;
  FaultConfig config;
  config.outgoing.corrupt = 0.0002;  // about one frame in six damaged (RLE frames of ~900 bytes)
  config.seed = 5;
  FaultChannel faulty(pipe.hand(), config);
  sim_test::FakeTactilePlant plant;
  for (std::size_t i = 0; i < plant.texels.size(); ++i) plant.texels[i] = static_cast<std::uint16_t>(i * 8);
  DsaconServerConfig server_config;
  server_config.boot_delay_s = 0.0;
  DsaconServer server(plant, server_config);
  sdh::dsacon::Client client;
  for (double now_s = 0.0; now_s < 10.0; now_s += 0.002) {
    faulty.set_time(now_s);
    faulty.service();
    server.poll(now_s, faulty);
    faulty.service();
    client.poll(now_s, pipe.host());
  }
  REQUIRE(client.state() == sdh::dsacon::ClientState::streaming);
  CHECK(faulty.counters().corrupted > 10);
  CHECK(client.parser_counters().crc_errors > 5);
  CHECK(client.counters().frames > 200);
  REQUIRE(client.latest_frame() != nullptr);
  CHECK(client.latest_frame()->texels[100] == 800);
}
