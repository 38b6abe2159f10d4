// SPDX-License-Identifier: Apache-2.0
// The SDH2 firmware server's replies, byte for byte, against strings written from the protocol
// reference (docs: /work/shared/reference/sdh2-protocol.md), on a MemoryPipe.
#include "sdh/sim/sdh2_server.hpp"

#include "sdh/link/memory_channel.hpp"

#include "bytes.hpp"
#include "fake_plants.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace sdh::sim;
using namespace sdh::test;
using Catch::Detail::Approx;
using sdh::link::MemoryPipe;
using sim_test::FakeJointPlant;

namespace {

struct Rig {
  MemoryPipe pipe;
  FakeJointPlant plant;
  Sdh2Server server;
  double now_s = 0.0;

  explicit Rig(const Sdh2ServerConfig& config = {}) : server(plant, config) {}

  // Sends `request`, lets the server answer it and returns all it sent within 50 ms.
  Bytes exchange(const Bytes& request) {
    REQUIRE(pipe.host().send(request) == request.size());
    return run(0.05);
  }
  Bytes run(double duration_s) {
    Bytes out;
    const double end_s = now_s + duration_s;
    for (; now_s < end_s; now_s += 0.001) {
      server.poll(now_s, pipe.hand());
      std::array<std::uint8_t, 512> chunk{};
      while (const std::size_t n = pipe.host().receive(chunk)) out.insert(out.end(), chunk.begin(), chunk.begin() + n);
    }
    return out;
  }
};

std::string text(const Bytes& bytes) { return {bytes.begin(), bytes.end()}; }

}  // namespace

TEST_CASE("sdh2 server identifies itself as a real SDH2 does") {
  Rig rig;
  CHECK(text(rig.exchange(ascii("ver\r\n"))) == "VER=0.0.3.3\r\n");
  CHECK(text(rig.exchange(ascii("numaxis\r\n"))) == "NUMAXIS=7\r\n");
  CHECK(text(rig.exchange(ascii("vlim\r\n"))) == "VLIM=83,140,200,140,200,140,200\r\n");
  CHECK(text(rig.exchange(ascii("alim\r\n"))) == "ALIM=5000,400,1500,400,1500,400,1500\r\n");
  CHECK(text(rig.exchange(ascii("p_min\r\n"))) == "P_MIN=0,-90,-90,-90,-90,-90,-90\r\n");
  CHECK(text(rig.exchange(ascii("P_MAX\r\n"))) == "P_MAX=90,90,90,90,90,90,90\r\n");
  CHECK(text(rig.exchange(ascii("con\r\n"))) == "CON=0\r\n");
  CHECK(text(rig.exchange(ascii("ver_date\r\n"))).rfind("VER_DATE=", 0) == 0);
  CHECK(text(rig.exchange(ascii("id\r\n"))).rfind("ID=", 0) == 0);
  CHECK(text(rig.exchange(ascii("sn\r\n"))).rfind("SN=", 0) == 0);
}

TEST_CASE("sdh2 server answers after its latency and not before") {
  Sdh2ServerConfig config;
  config.reply_latency_s = 0.005;
  Rig rig(config);
  REQUIRE(rig.pipe.host().send(ascii("ver\r\n")) == 5);
  CHECK(rig.run(0.0045).empty());
  CHECK(text(rig.run(0.002)) == "VER=0.0.3.3\r\n");
}

TEST_CASE("sdh2 server sets targets and starts the move with m") {
  Rig rig;
  CHECK(text(rig.exchange(ascii("p=0,-10,10,-10,10,-10,10\r\n"))) == "P=0,-10,10,-10,10,-10,10\r\n");
  CHECK(rig.plant.targets_deg[1] == Approx(-10));
  CHECK(text(rig.exchange(ascii("p(3)=12.5\r\n"))) == "P(3)=12.5\r\n");
  // SDHLibrary-CPP writes one axis in ASCII as "%s(%d)=%12.3f": the value padded with spaces.
  CHECK(text(rig.exchange(ascii("p(3)=      12.500\r\n"))) == "P(3)=12.5\r\n");
  CHECK(rig.plant.targets_deg[3] == Approx(12.5));
  CHECK(text(rig.exchange(ascii("p(3)\r\n"))) == "P(3)=12.5\r\n");
  CHECK(rig.plant.moves == 0);
  // The duration comes back at once; nothing follows when the move ends.
  CHECK(text(rig.exchange(ascii("m\r\n"))) == "M=4.51\r\n");
  CHECK(rig.plant.moves == 1);
  CHECK(rig.run(0.5).empty());
  CHECK(text(rig.exchange(ascii("pos\r\n"))) == "POS=0,-10,10,12.5,10,-10,10\r\n");
  CHECK(text(rig.exchange(ascii("stop\r\n"))) == "STOP\r\n");
  CHECK(rig.plant.stops == 1);
}

TEST_CASE("sdh2 server's m enables the axes a previous client's close powered off, without a word") {
  // SDHLibrary-CPP's Close() writes power=0 for every axis; the next program's MoveHand() sends
  // only p and m. Firmware before 0.0.3.1 printed "@Enabling all axis" first; today's library
  // reads exactly one line for m and would take that one for the reply.
  Rig rig;
  CHECK(text(rig.exchange(ascii("power=0,0,0,0,0,0,0\r\n"))) == "POWER=0,0,0,0,0,0,0\r\n");
  CHECK_FALSE(rig.plant.powered[3]);
  CHECK(text(rig.exchange(ascii("m\r\n"))) == "M=4.51\r\n");
  CHECK(rig.plant.moves == 1);
  for (const bool on : rig.plant.powered) CHECK(on);
  CHECK(text(rig.exchange(ascii("power\r\n"))) == "POWER=1,1,1,1,1,1,1\r\n");
}

TEST_CASE("sdh2 server reads measurements and settings") {
  Rig rig;
  using enum sdh::sdh2::AxisState;
  rig.plant.states = {idle, positioning, positioning, idle, idle, disabled, limits_reached};
  CHECK(text(rig.exchange(ascii("state\r\n"))) == "STATE=0,1,1,0,0,6,7\r\n");
  CHECK(text(rig.exchange(ascii("vel\r\n"))) == "VEL=1,2,3,4,5,6,7\r\n");
  CHECK(text(rig.exchange(ascii("rvel(2)\r\n"))) == "RVEL(2)=3\r\n");
  CHECK(text(rig.exchange(ascii("temp\r\n"))) == "TEMP=30,31,32,33,34,35,36,40,41\r\n");
  CHECK(text(rig.exchange(ascii("v\r\n"))) == "V=40,40,40,40,40,40,40\r\n");
  CHECK(text(rig.exchange(ascii("a\r\n"))) == "A=100,100,100,100,100,100,100\r\n");
  CHECK(text(rig.exchange(ascii("power=0,0,0,0,0,0,0\r\n"))) == "POWER=0,0,0,0,0,0,0\r\n");
  CHECK_FALSE(rig.plant.powered[0]);
  CHECK(text(rig.exchange(ascii("ilim=0.5,0.5,0.5,0.5,0.5,0.5,0.5\r\n"))) == "ILIM=0.5,0.5,0.5,0.5,0.5,0.5,0.5\r\n");
  CHECK(text(rig.exchange(ascii("igrip(1)=0.4\r\n"))) == "IGRIP(1)=0.4\r\n");
  CHECK(text(rig.exchange(ascii("ihold(1)\r\n"))) == "IHOLD(1)=0.1\r\n");
  CHECK(text(rig.exchange(ascii("con=1\r\n"))) == "CON=1\r\n");
  CHECK(rig.plant.controller == sdh::sdh2::Controller::velocity);
  CHECK(text(rig.exchange(ascii("vp=0\r\n"))) == "VP=0\r\n");
  CHECK(rig.plant.profile == sdh::sdh2::VelocityProfile::sin_square);
  CHECK(text(rig.exchange(ascii("tpap=0,10,10,10,10,10,10\r\n"))) == "TPAP=0,-10,10,-10,10,-10,10\r\n");
  CHECK(rig.plant.targets_deg[1] == Approx(10));
  CHECK(text(rig.exchange(ascii("tvav(2)=-20\r\n"))) == "TVAV(2)=3\r\n");
  CHECK(rig.plant.velocities_deg_s[2] == Approx(-20));
}

TEST_CASE("sdh2 server: selecting a controller starts it with the firmware's defaults") {
  // SDHLibrary-CPP's SetController(), for firmware 0.0.2.7 and later: velocity controllers start
  // at velocity 0 (and the ramp's at 100 °/s²), the pose controller at 40 °/s, 100 °/s² and 0°.
  Rig rig;
  CHECK(text(rig.exchange(ascii("a=50,50,50,50,50,50,50\r\n"))) == "A=50,50,50,50,50,50,50\r\n");
  CHECK(text(rig.exchange(ascii("p=10,10,10,10,10,10,10\r\n"))) == "P=10,10,10,10,10,10,10\r\n");
  CHECK(text(rig.exchange(ascii("con=0\r\n"))) == "CON=0\r\n");  // unchanged: nothing reset
  CHECK(text(rig.exchange(ascii("a\r\n"))) == "A=50,50,50,50,50,50,50\r\n");
  CHECK(text(rig.exchange(ascii("con=2\r\n"))) == "CON=2\r\n");
  CHECK(rig.plant.controller == sdh::sdh2::Controller::velocity_acceleration);
  CHECK(text(rig.exchange(ascii("v\r\n"))) == "V=0,0,0,0,0,0,0\r\n");
  CHECK(text(rig.exchange(ascii("a\r\n"))) == "A=100,100,100,100,100,100,100\r\n");
  CHECK(rig.plant.velocities_deg_s[2] == 0.0);
  // Negative velocities are the velocity controllers' business: they act at once, no `m`.
  CHECK(text(rig.exchange(ascii("v=0,0,-40,0,0,0,0\r\n"))) == "V=0,0,-40,0,0,0,0\r\n");
  CHECK(rig.plant.velocities_deg_s[2] == Approx(-40));
  CHECK(rig.plant.moves == 0);
  CHECK(text(rig.exchange(ascii("stop\r\n"))) == "STOP\r\n");
  CHECK(text(rig.exchange(ascii("v\r\n"))) == "V=0,0,0,0,0,0,0\r\n");
  CHECK(text(rig.exchange(ascii("con=0\r\n"))) == "CON=0\r\n");
  CHECK(text(rig.exchange(ascii("v\r\n"))) == "V=40,40,40,40,40,40,40\r\n");
  CHECK(text(rig.exchange(ascii("p\r\n"))) == "P=0,0,0,0,0,0,0\r\n");
  CHECK(rig.plant.targets_deg[1] == 0.0);
}

TEST_CASE("sdh2 server runs the built-in grasps to their end, then answers with the duration") {
  // SDHLibrary-CPP's GripHand(): vp=0, selgrip=N, vp=0, grip=close,velocity; the replies
  // SELGRIP=<duration>,<grasp> and GRIP=<duration>,<close> (firmware 0.0.3.1 on).
  Rig rig;
  CHECK(text(rig.exchange(ascii("p=10,10,10,10,10,10,10\r\n"))) == "P=10,10,10,10,10,10,10\r\n");
  CHECK(text(rig.exchange(ascii("power=0,0,0,0,0,0,0\r\n"))) == "POWER=0,0,0,0,0,0,0\r\n");
  REQUIRE(rig.pipe.host().send(ascii("selgrip=1\r\nver\r\n")) == 16);
  CHECK(rig.run(4.0).empty());  // the fake plant's moves take 4.51 s
  CHECK(text(rig.run(1.0)) == "SELGRIP=4.51,1\r\nVER=0.0.3.3\r\n");
  CHECK(rig.plant.actual_deg[0] == Approx(0.0));    // the parallel grasp's base rotation
  CHECK(rig.plant.actual_deg[1] == Approx(-76.0));  // open: the last close ratio, 0
  // The base disabled afterwards, the hold currents left as the current limits.
  CHECK(text(rig.exchange(ascii("power\r\n"))) == "POWER=0,1,1,1,1,1,1\r\n");
  CHECK(text(rig.exchange(ascii("ilim\r\n"))) == "ILIM=0.1,0.1,0.1,0.1,0.1,0.1,0.1\r\n");
  // The host's targets are as they were.
  CHECK(text(rig.exchange(ascii("p\r\n"))) == "P=10,10,10,10,10,10,10\r\n");

  REQUIRE(rig.pipe.host().send(ascii("grip=0.100000,40.000000\r\n")) == 25);
  CHECK(rig.run(4.0).empty());
  CHECK(text(rig.run(1.0)) == "GRIP=4.51,0.1\r\n");
  // The library's one sample of a real hand: parallel at 0.1 is -66.8° proximal, 66.8° distal.
  CHECK(rig.plant.actual_deg[1] == Approx(-66.8));
  CHECK(rig.plant.actual_deg[2] == Approx(66.8));
  CHECK(rig.plant.actual_deg[0] == Approx(0.0));  // grip leaves the base alone
  CHECK(text(rig.exchange(ascii("power\r\n"))) == "POWER=0,1,1,1,1,1,1\r\n");

  // The next m moves to the host's targets at the host's velocities.
  CHECK(text(rig.exchange(ascii("m\r\n"))) == "M=4.51\r\n");
  CHECK(rig.plant.targets_deg[1] == Approx(10.0));
  CHECK(rig.plant.velocities_deg_s[1] == Approx(40.0));
  CHECK(rig.plant.actual_deg[1] == Approx(10.0));

  CHECK(text(rig.exchange(ascii("selgrip=4\r\n"))) == "E24\r\n");
  CHECK(text(rig.exchange(ascii("grip=1.5,40\r\n"))) == "E24\r\n");
  CHECK(text(rig.exchange(ascii("grip=0.5\r\n"))) == "E14\r\n");
}

TEST_CASE("sdh2 server refuses what it cannot do with the firmware's codes") {
  Rig rig;
  CHECK(text(rig.exchange(ascii("frobnicate\r\n"))) == "E13\r\n");
  CHECK(text(rig.exchange(ascii("p(1)=95\r\n"))) == "E24\r\n");
  CHECK(text(rig.exchange(ascii("p=-1,0,0,0,0,0,0\r\n"))) == "E24\r\n");
  CHECK(rig.plant.targets_deg[1] == Approx(-10));  // a refused write changes nothing
  CHECK(text(rig.exchange(ascii("v(0)=84\r\n"))) == "E24\r\n");
  CHECK(text(rig.exchange(ascii("a(1)=401\r\n"))) == "E24\r\n");
  CHECK(text(rig.exchange(ascii("ilim(1)=1.5\r\n"))) == "E24\r\n");
  CHECK(text(rig.exchange(ascii("con=3\r\n"))) == "E24\r\n");
  CHECK(text(rig.exchange(ascii("p(7)\r\n"))) == "E26\r\n");
  CHECK(text(rig.exchange(ascii("pos=1,2,3,4,5,6,7\r\n"))) == "E12\r\n");
  CHECK(text(rig.exchange(ascii("ref\r\n"))) == "E4\r\n");
  CHECK(rig.server.counters().error_replies == 10);
}

TEST_CASE("sdh2 server answers the resync line with nothing") {
  Rig rig;
  CHECK(rig.exchange(hex("20 0d 0a")).empty());
  CHECK(rig.server.parser_counters().empty_lines == 1);
  // It ends a half command left on the line, which the firmware then carries out: the host
  // drains that reply.
  CHECK(rig.exchange(ascii("p=1,2")).empty());
  CHECK(text(rig.exchange(hex("20 0d 0a"))) == "P=1,2,10,-10,10,-10,10\r\n");
}

TEST_CASE("sdh2 server speaks binary on the same stream") {
  Rig rig;
  // The reference's worked example: p = [0, -10, 10, -10, 10, -10, 10].
  const Bytes worked_example = hex("85 1d 07 00000000 000020c1 00002041 000020c1 00002041 000020c1 00002041");
  CHECK(rig.exchange(worked_example) ==
        hex("85 1e 07 00 00000000 000020c1 00002041 000020c1 00002041 000020c1 00002041"));
  CHECK(rig.exchange(hex("83 01 00")) ==
        hex("83 1e 07 00 00000000 000020c1 00002041 000020c1 00002041 000020c1 00002041"));
  CHECK(rig.exchange(hex("87 01 00")) ==
        hex("87 1e 01 00 ec519040 00000000 00000000 00000000 00000000 00000000 00000000"));
  // Out of range: the status says so and no value is valid.
  CHECK(rig.exchange(hex("85 1d 07 0000be42 000020c1 00002041 000020c1 00002041 000020c1 00002041")) ==
        hex("85 1e 00 18 00000000 00000000 00000000 00000000 00000000 00000000 00000000"));
  // A mode written in binary takes the first of the 7 floats: con = 1.
  CHECK(rig.exchange(hex("8a 1d 07 0000803f 00000000 00000000 00000000 00000000 00000000 00000000")) ==
        hex("8a 1e 01 00 0000803f 00000000 00000000 00000000 00000000 00000000 00000000"));
  CHECK(rig.plant.controller == sdh::sdh2::Controller::velocity);
  // ASCII in between is still understood.
  CHECK(text(rig.exchange(ascii("ver\r\n"))) == "VER=0.0.3.3\r\n");
}

TEST_CASE("sdh2 server partial binary write: only the 0.0.2.16 firmware zeroes the other axes") {
  const Bytes partial = hex("85 09 02 00000000 00004841");  // p = [0, 12.5]
  SECTION("current firmware keeps them") {
    Rig rig;
    CHECK(rig.exchange(partial) == hex("85 1e 07 00 00000000 00004841 00002041 000020c1 00002041 000020c1 00002041"));
  }
  SECTION("0.0.2.16 zeroes them") {
    Sdh2ServerConfig config;
    config.partial_binary_write_zeroes_others = true;
    Rig rig(config);
    CHECK(rig.exchange(partial) == hex("85 1e 07 00 00000000 00004841 00000000 00000000 00000000 00000000 00000000"));
    CHECK(rig.plant.targets_deg[2] == Approx(0));
  }
}

TEST_CASE("sdh2 server keeps a crashed client's half command across a reconnect") {
  // A channel whose connection can be cut and restored, over a MemoryPipe.
  struct Switchable final : sdh::link::ByteChannel {
    explicit Switchable(sdh::link::ByteChannel& inner_channel) : inner(inner_channel) {}
    sdh::link::ByteChannel& inner;
    bool up = true;
    std::size_t receive(std::span<std::uint8_t> out) override { return inner.receive(out); }
    std::size_t send(std::span<const std::uint8_t> bytes) override { return up ? inner.send(bytes) : 0; }
    void service() override {}
    bool connected() const override { return up; }
  };
  for (const bool keep : {true, false}) {
    Sdh2ServerConfig config;
    config.keep_stale_bytes_on_reconnect = keep;
    MemoryPipe pipe;
    FakeJointPlant plant;
    Sdh2Server server(plant, config);
    Switchable hand(pipe.hand());
    REQUIRE(pipe.host().send(ascii("ver\r\nver_da")) == 11);
    server.poll(0.0, hand);
    hand.up = false;
    server.poll(0.001, hand);
    hand.up = true;
    REQUIRE(pipe.host().send(ascii("\r\n")) == 2);
    for (double t = 0.002; t < 0.05; t += 0.001) server.poll(t, hand);
    std::array<std::uint8_t, 256> chunk{};
    const std::size_t n = pipe.host().receive(chunk);
    const std::string got(chunk.begin(), chunk.begin() + n);
    CHECK(server.counters().reconnects == 1);
    if (keep) {
      // The old reply, then the new client's "\r\n" completing the old half command.
      CHECK(got == "VER=0.0.3.3\r\nE13\r\n");
    } else {
      CHECK(got.empty());
    }
  }
}
