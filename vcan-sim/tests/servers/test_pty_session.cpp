// SPDX-License-Identifier: Apache-2.0
// The emulator's pseudo-terminal end, with the daemon's own SerialByteChannel opening the link as
// it would a USB-serial adapter's by-id path: the tactile session, a peer that comes and goes (the
// SDH2 server's `ver` answering), and an adapter unplugged and plugged in again.
#include "sdh/link/serial_channel.hpp"
#include "sdh/sim/pty_channel.hpp"

#include "fake_plants.hpp"
#include "session.hpp"
#include "temp_dir.hpp"

#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <climits>
#include <fstream>
#include <functional>
#include <string>
#include <thread>

using namespace sdh::sim;
using sdh::link::SerialByteChannel;
using sdh::test::TempDir;
using sim_test::FakeJointPlant;
using sim_test::FakeTactilePlant;

namespace {

constexpr double kStep_s = 0.0005;
const SerialByteChannel::Timing kFastRetry{.first_retry_s = 0.01, .max_retry_s = 0.05, .node_check_s = 0.05};

double clock_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// Real time for the session: each tick sleeps a step, then reads the clock.
std::function<void(double)> paced(const std::function<void(double)>& tick) {
  return [tick](double) {
    std::this_thread::sleep_for(std::chrono::duration<double>(kStep_s));
    tick(clock_s());
  };
}

PtyChannel pty_at(const std::string& link) {
  PtyChannel::Opened opened = PtyChannel::open(link);
  INFO(opened.error);
  REQUIRE(opened.channel);
  return std::move(*opened.channel);
}

SerialByteChannel serial_on(const std::string& device) {
  SerialByteChannel::Opened opened = SerialByteChannel::open(device, SerialByteChannel::kDefaultBaud, kFastRetry);
  INFO(opened.error);
  REQUIRE(opened.channel);
  return std::move(*opened.channel);
}

std::string link_target(const std::string& link) {
  std::array<char, PATH_MAX> target{};
  const ssize_t n = ::readlink(link.c_str(), target.data(), target.size() - 1);
  return n > 0 ? std::string(target.data(), static_cast<std::size_t>(n)) : std::string();
}

bool exists(const std::string& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0;
}

}  // namespace

TEST_CASE("pty dsacon client brings up the server over a pseudo-terminal and streams") {
  TempDir dir;
  PtyChannel hand = pty_at(dir / "tactile");
  FakeTactilePlant plant;
  DsaconServerConfig server_config;
  server_config.boot_delay_s = 0.1;
  DsaconServer server(plant, server_config);
  SerialByteChannel host = serial_on(dir / "tactile");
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

TEST_CASE("pty end: nobody there until the slave is opened, a peer that leaves, an unplug and a return") {
  TempDir dir;
  const std::string link = dir / "usb-FTDI_FT1234AB-if00-port0";
  PtyChannel hand = pty_at(link);
  FakeJointPlant plant;
  Sdh2Server server(plant);
  const std::array<std::uint8_t, 3> reply{'x', 'y', 'z'};
  hand.service();
  CHECK_FALSE(hand.connected());
  CHECK(hand.send(reply) == 0);  // nobody to read it: no stale reply waits for the next program

  const auto tick_until = [&](SerialByteChannel& host, const std::function<bool()>& done) {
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
  const auto ask_ver = [&](SerialByteChannel& host) {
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
    SerialByteChannel first = serial_on(link);
    CHECK(ask_ver(first) == "VER=0.0.3.3\r\n");
  }
  // The daemon closed the port: the master reads EIO from now on, which is nobody there.
  for (int i = 0; i < 5; ++i) hand.service();
  CHECK_FALSE(hand.connected());
  CHECK(hand.counters().peer_closes == 1);
  CHECK(hand.counters().last_errno == 0);

  SerialByteChannel host = serial_on(link);
  CHECK(ask_ver(host) == "VER=0.0.3.3\r\n");
  CHECK(hand.counters().peer_opens == 2);

  // Pulled out: the daemon's end hangs up and finds no device behind the link.
  hand.unplug();
  CHECK_FALSE(exists(link));
  CHECK_FALSE(hand.plugged());
  REQUIRE(tick_until(host, [&] { return host.counters().disconnects == 1 && host.counters().open_failures > 0; }));
  CHECK_FALSE(host.connected());

  // Plugged in again: a new pseudo-terminal behind the same link, found by the retries.
  REQUIRE(hand.plug());
  CHECK(link_target(link) == hand.slave_path());
  CHECK(ask_ver(host) == "VER=0.0.3.3\r\n");
  CHECK(host.counters().opens == 2);
  CHECK(hand.counters().unplugs == 1);
}

TEST_CASE("pty end replaces a stale link, refuses anything else, and removes its link at the end") {
  TempDir dir;
  const std::string link = dir / "tactile";
  REQUIRE(::symlink("/dev/pts/nonexistent", link.c_str()) == 0);  // left by a killed emulator
  {
    PtyChannel hand = pty_at(link);
    CHECK(link_target(link) == hand.slave_path());
  }
  CHECK_FALSE(exists(link));

  const std::string file = dir / "a-file";
  std::ofstream(file) << "keep me\n";
  PtyChannel::Opened refused = PtyChannel::open(file);
  CHECK_FALSE(refused.channel);
  CHECK(refused.error ==
        "pseudo-terminal link " + file + ": something other than a symbolic link is there; not replaced");
  CHECK(exists(file));

  PtyChannel::Opened no_dir = PtyChannel::open(dir / "missing/tactile");
  CHECK_FALSE(no_dir.channel);
  CHECK(no_dir.error == "pseudo-terminal link " + (dir / "missing/tactile") + ": No such file or directory");
}
