// SPDX-License-Identifier: Apache-2.0
// The SDH2 firmware server on RS-232, where binary messages carry a CRC16: its replies byte for
// byte on a MemoryPipe, a request with a bad CRC refused as the firmware's crc_error and not
// acted on, and the daemon's own Exchange against it through a pseudo-terminal opened by the
// daemon's SerialByteChannel, as a USB-serial adapter would be.
#include "sdh/link/memory_channel.hpp"
#include "sdh/link/sdh2_exchange.hpp"
#include "sdh/link/sdh2_hand_encode.hpp"
#include "sdh/link/serial_channel.hpp"
#include "sdh/sim/pty_channel.hpp"
#include "sdh/sim/sdh2_server.hpp"

#include "bytes.hpp"
#include "fake_plants.hpp"
#include "temp_dir.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <chrono>
#include <optional>
#include <thread>
#include <vector>

using namespace sdh::sim;
using namespace sdh::test;
using Catch::Detail::Approx;
using sdh::link::MemoryPipe;
using sdh::link::SerialByteChannel;
using sdh::sdh2::BinaryCrc;
using sim_test::FakeJointPlant;

namespace {

Sdh2ServerConfig rs232() {
  Sdh2ServerConfig config;
  config.binary_crc = BinaryCrc::crc16;
  return config;
}

struct Rig {
  MemoryPipe pipe;
  FakeJointPlant plant;
  Sdh2Server server{plant, rs232()};
  double now_s = 0.0;

  Bytes exchange(const Bytes& request) {
    REQUIRE(pipe.host().send(request) == request.size());
    Bytes out;
    for (const double end_s = now_s + 0.05; now_s < end_s; now_s += 0.001) {
      server.poll(now_s, pipe.hand());
      std::array<std::uint8_t, 512> chunk{};
      while (const std::size_t n = pipe.host().receive(chunk)) out.insert(out.end(), chunk.begin(), chunk.begin() + n);
    }
    return out;
  }
};

Bytes response(sdh::sdh2::Command command, sdh::sdh2::ReturnCode status, const std::vector<double>& values) {
  std::array<std::uint8_t, 64> out{};
  const std::size_t n = sdh::sdh2::encode_binary_response(out, command, status, values, BinaryCrc::crc16);
  REQUIRE(n == 34);
  return Bytes(out.begin(), out.begin() + static_cast<long>(n));
}

// p = [20, -30, 30, -30, 30, -30, 30] on RS-232 (the encoder's bytes are checked in the codec's tests).
Bytes p_write_crc() {
  std::array<std::uint8_t, 64> out{};
  const std::array<double, 7> values{20, -30, 30, -30, 30, -30, 30};
  const std::size_t n = sdh::sdh2::encode_binary_write(out, sdh::sdh2::Command::p, values, BinaryCrc::crc16);
  REQUIRE(n == 33);
  return Bytes(out.begin(), out.begin() + static_cast<long>(n));
}

}  // namespace

TEST_CASE("sdh2 server on RS-232 answers binary requests with the CRC16, ASCII as everywhere") {
  Rig rig;
  CHECK(rig.exchange(p_write_crc()) ==
        response(sdh::sdh2::Command::p, sdh::sdh2::ReturnCode::ok, {20, -30, 30, -30, 30, -30, 30}));
  CHECK(rig.plant.targets_deg[1] == Approx(-30));
  // The pos read of the codec's worked example, and the protocol reference's reply with its CRC
  // (the fake plant's angles until a move).
  CHECK(rig.exchange(hex("83 03 00 dc 1e")) ==
        hex("83 20 07 00 00000000 000020c1 00002041 000020c1 00002041 000020c1 00002041 4e 5a"));
  CHECK(rig.exchange(ascii("ver\r\n")) == ascii("VER=0.0.3.3\r\n"));
  CHECK(rig.server.parser_counters().crc_errors == 0);
}

TEST_CASE("sdh2 server on RS-232 refuses a request with a bad CRC16 with crc_error and does not act on it") {
  Rig rig;
  const auto before = rig.plant.targets_deg;
  Bytes damaged = p_write_crc();
  damaged[10] ^= 0x40;  // axis 1's target: -30 would become another angle
  CHECK(rig.exchange(damaged) == response(sdh::sdh2::Command::p, sdh::sdh2::ReturnCode::crc_error, {}));
  CHECK(rig.plant.targets_deg == before);
  CHECK(rig.server.counters().target_writes == 0);
  CHECK(rig.server.counters().error_replies == 1);
  CHECK(rig.server.parser_counters().crc_errors == 1);
  // A request without its CRC (as on CAN) is no message on RS-232: not answered, not acted on.
  CHECK(rig.exchange(hex("83 01 00")).empty());
  // The next good one is answered.
  CHECK(rig.exchange(p_write_crc()).size() == 34);
  CHECK(rig.plant.targets_deg[1] == Approx(-30));
}

TEST_CASE("the host's exchange with the CRC16 against the server on a pseudo-terminal") {
  TempDir dir;
  const std::string link = dir / "usb-FTDI_FT5678CD-if00-port0";
  PtyChannel::Opened opened_pty = PtyChannel::open(link);
  INFO(opened_pty.error);
  REQUIRE(opened_pty.channel);
  PtyChannel hand = std::move(*opened_pty.channel);
  FakeJointPlant plant;
  Sdh2Server server(plant, rs232());
  SerialByteChannel::Opened opened = SerialByteChannel::open(link, SerialByteChannel::kDefaultBaud, {});
  INFO(opened.error);
  REQUIRE(opened.channel);
  SerialByteChannel host = std::move(*opened.channel);
  sdh::sdh2::ExchangeConfig config;
  config.binary_crc = BinaryCrc::crc16;
  sdh::sdh2::Exchange exchange(config);
  const std::array<double, 7> targets{20, -30, 30, -30, 30, -30, 30};
  REQUIRE(exchange.submit(sdh::sdh2::binary_write_request(sdh::sdh2::Command::p, targets, 1)));
  REQUIRE(exchange.submit(sdh::sdh2::binary_read_request(sdh::sdh2::Command::pos, 2)));
  REQUIRE(exchange.submit(sdh::sdh2::ascii_read_request(sdh::sdh2::Command::ver, 3)));
  std::vector<sdh::sdh2::Result> results;
  const auto start = std::chrono::steady_clock::now();
  while (results.size() < 3 && std::chrono::steady_clock::now() - start < std::chrono::seconds(5)) {
    const double now_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    hand.service();
    server.poll(now_s, hand);
    hand.service();
    host.service();
    if (std::optional<sdh::sdh2::Result> r = exchange.poll(now_s, host)) results.push_back(*r);
    host.service();
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  REQUIRE(results.size() == 3);
  for (const auto& r : results) CHECK(r.outcome == sdh::sdh2::Outcome::completed);
  CHECK(results[1].reply.values[1] == Approx(-10));  // the fake plant moves only with m
  CHECK(results[2].reply.text_view() == "0.0.3.3");
  CHECK(exchange.parser_counters().crc_errors == 0);
  CHECK(server.parser_counters().crc_errors == 0);
  CHECK(server.parser_counters().binary_requests == 2);
}
