// SPDX-License-Identifier: Apache-2.0
// The servers behind the emulator's TCP listening end on loopback, with the daemon's own
// TcpByteChannel as the client: the same sessions as on the MemoryPipe, on a real clock.
#include "sdh/link/tcp_channel.hpp"
#include "sdh/sim/tcp_listen_channel.hpp"

#include "fake_plants.hpp"
#include "session.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <thread>

using namespace sdh::sim;
using sdh::link::TcpByteChannel;
using sim_test::FakeJointPlant;
using sim_test::FakeTactilePlant;

namespace {

constexpr double kStep_s = 0.0005;

double clock_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// Real time for the session: each tick sleeps a step, then reads the clock.
struct RealClock {
  double now_s = clock_s();
  std::function<void(double)> paced(const std::function<void(double)>& tick) {
    return [this, tick](double) {
      std::this_thread::sleep_for(std::chrono::duration<double>(kStep_s));
      now_s = clock_s();
      tick(now_s);
    };
  }
};

TcpListenChannel listen_on_any_port() {
  TcpListenChannel::Opened opened = TcpListenChannel::open(0);
  INFO(opened.error);
  REQUIRE(opened.channel);
  return std::move(*opened.channel);
}

TcpByteChannel connect_to(std::uint16_t port, TcpByteChannel::Timing timing = {}) {
  TcpByteChannel::Opened opened = TcpByteChannel::resolve("127.0.0.1", port, timing);
  INFO(opened.error);
  REQUIRE(opened.channel);
  return std::move(*opened.channel);
}

}  // namespace

TEST_CASE("tcp host exchange runs the sdh2 session against the server on loopback") {
  TcpListenChannel hand = listen_on_any_port();
  CHECK(hand.port() != 0);
  FakeJointPlant plant;
  Sdh2Server server(plant);
  TcpByteChannel host = connect_to(hand.port());
  sdh::sdh2::ExchangeConfig config;
  config.drain_s = 0.05;
  sdh::sdh2::Exchange exchange(config);
  RealClock clock;
  double sim_s = 0.0;
  sim_test::sdh2_bring_up_and_session(exchange, host, plant, sim_s, kStep_s, clock.paced([&](double t) {
    hand.service();
    server.poll(t, hand);
    hand.service();
    host.service();
  }));
  CHECK(hand.counters().accepted == 1);
  CHECK(exchange.counters().retries == 1);  // the refused target, asked once more
}

TEST_CASE("tcp dsacon client brings up the server on loopback and streams") {
  TcpListenChannel hand = listen_on_any_port();
  FakeTactilePlant plant;
  DsaconServerConfig server_config;
  server_config.boot_delay_s = 0.1;
  DsaconServer server(plant, server_config);
  TcpByteChannel host = connect_to(hand.port());
  sdh::dsacon::ClientConfig client_config;
  client_config.stop_reply_timeout_s = 0.2;
  client_config.flush_s = 0.1;
  sdh::dsacon::Client client(client_config);
  RealClock clock;
  double sim_s = 0.0;
  sim_test::dsacon_bring_up(client, plant, sim_s, kStep_s, 5.0, clock.paced([&](double t) {
    hand.service();
    server.poll(t, hand);
    hand.service();
    host.service();
    client.poll(t, host);
    host.service();
  }));
}

TEST_CASE("tcp listening end replaces its client and survives disconnects") {
  TcpListenChannel hand = listen_on_any_port();
  FakeJointPlant plant;
  Sdh2Server server(plant);
  auto tick_until = [&](TcpByteChannel& host, const std::function<bool()>& done) {
    const double end_s = clock_s() + 2.0;
    while (clock_s() < end_s) {
      hand.service();
      server.poll(clock_s(), hand);
      hand.service();
      host.service();
      if (done()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
  };
  auto ask_ver = [&](TcpByteChannel& host) {
    REQUIRE(tick_until(host, [&] { return host.connected() && hand.connected(); }));
    const std::string request = "ver\r\n";
    REQUIRE(host.send(std::span(reinterpret_cast<const std::uint8_t*>(request.data()), request.size())) == 5);
    std::string got;
    tick_until(host, [&] {
      std::array<std::uint8_t, 64> chunk{};
      const std::size_t n = host.receive(chunk);
      got.append(chunk.begin(), chunk.begin() + n);
      return got.find('\n') != std::string::npos;
    });
    return got;
  };
  {
    // Replaced, it would reconnect after its retry time: long enough not to replace the second.
    TcpByteChannel first = connect_to(hand.port(), {2.0, 30.0, 30.0});
    CHECK(ask_ver(first) == "VER=0.0.3.3\r\n");
    TcpByteChannel second = connect_to(hand.port());
    CHECK(ask_ver(second) == "VER=0.0.3.3\r\n");
    CHECK(hand.counters().replaced == 1);
    CHECK(hand.counters().accepted == 2);
  }
  // Both closed: the listening end notices and takes the next client.
  TcpByteChannel probe = connect_to(hand.port());
  CHECK(ask_ver(probe) == "VER=0.0.3.3\r\n");
  CHECK(hand.counters().accepted == 3);
  CHECK(hand.counters().disconnects + hand.counters().replaced >= 2);
}
