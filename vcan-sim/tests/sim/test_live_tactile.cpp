// SPDX-License-Identifier: Apache-2.0
// sdh-sim live on TCP loopback, its tactile controller seen by the daemon's own DSACON32m
// client: a short --tactile-boot-s lets it stream within a second, and --tactile-dropout stops
// the pushed frames for its window, after which they resume.
#include "sdh/link/dsacon_client.hpp"
#include "sdh/link/tcp_channel.hpp"

#include "live_sim.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

using sdh::dsacon::Client;
using sdh::dsacon::ClientState;
using sdh::link::TcpByteChannel;
using sim_test::clock_s;
using sim_test::LiveSim;

TEST_CASE("sdh-sim tactile dropout: the client's frames stop for the window, then resume") {
  // The window starts well after a bring-up that takes about half a second.
  constexpr double kDropoutStart_s = 3.0;
  constexpr double kDropoutEnd_s = 4.5;
  LiveSim sim;
  REQUIRE(sim.start(SDH_SIM_BINARY, {"--scenario", SDH_SIM_SCENARIO_DIR "/wood_block.toml", "--tcp", "--sdh2-port", "0",
                                     "--tactile-port", "0", "--tactile-boot-s", "0.2", "--tactile-dropout", "3,4.5",
                                     "--seconds", "30"}));
  const LiveSim::Ports ports = sim.wait_for_tcp_ports(20.0);
  INFO(sim.output());
  REQUIRE(ports.tactile != 0);
  const double sim_start_s = clock_s();

  TcpByteChannel::Opened opened = TcpByteChannel::resolve("127.0.0.1", ports.tactile, {});
  REQUIRE(opened.channel);
  TcpByteChannel& host = *opened.channel;
  sdh::dsacon::ClientConfig config;
  config.stop_reply_timeout_s = 0.3;
  config.flush_s = 0.1;
  Client client(config);

  // Arrival times of the frames, from the sdh-sim's start-up line on; until the frames have
  // been back for a second after the window, or 20 s.
  std::vector<double> arrivals_s;
  std::uint64_t frames_seen = 0;
  const double deadline_s = clock_s() + 20.0;
  while (clock_s() < deadline_s) {
    const double now_s = clock_s();
    host.service();
    client.poll(now_s, host);
    host.service();
    if (client.counters().frames != frames_seen) {
      frames_seen = client.counters().frames;
      arrivals_s.push_back(now_s - sim_start_s);
    }
    if (!arrivals_s.empty() && arrivals_s.back() > kDropoutEnd_s + 1.0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  INFO("client state " << sdh::dsacon::client_state_name(client.state()) << ", " << arrivals_s.size() << " frames");
  REQUIRE(client.state() == ClientState::streaming);
  REQUIRE(arrivals_s.size() >= 2);

  const auto gap_end =
      std::adjacent_find(arrivals_s.begin(), arrivals_s.end(), [](double a, double b) { return b - a > 1.0; });
  REQUIRE(gap_end != arrivals_s.end());
  const double last_before_s = *gap_end;
  const double first_after_s = *(gap_end + 1);
  INFO("frames stopped at " << last_before_s << " s and resumed at " << first_after_s << " s");
  // Streaming before the window (30 frames/s), and back after it at the same rate.
  CHECK(gap_end - arrivals_s.begin() >= 10);
  // Where the window is, give or take the test's view of the program's start and the loopback.
  CHECK(last_before_s < kDropoutStart_s + 0.5);
  CHECK(first_after_s > kDropoutEnd_s - 0.5);
  const auto after = std::count_if(arrivals_s.begin(), arrivals_s.end(), [&](double t) { return t >= first_after_s; });
  CHECK(after >= 10);
  // The only long gap is the window's.
  CHECK(std::adjacent_find(gap_end + 1, arrivals_s.end(), [](double a, double b) { return b - a > 1.0; }) ==
        arrivals_s.end());

  REQUIRE(sim.stop(10.0) == 0);
  const std::string stopped = sim.wait_for_line("sdh-sim: stopped", 1.0);
  unsigned long long left_out = 0;
  const std::size_t at = stopped.find(" frames (");
  REQUIRE(at != std::string::npos);
  REQUIRE(std::sscanf(stopped.c_str() + at, " frames (%llu left out", &left_out) == 1);
  // 1.5 s at 30 frames/s, never more; fewer when the loop fell behind.
  CHECK(left_out > 0);
  CHECK(left_out <= 46);
}
