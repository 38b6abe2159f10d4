// SPDX-License-Identifier: Apache-2.0
// The DSACON32m server's packets, byte for byte where the reference fixes them
// (/work/shared/reference/dsacon32m-protocol.md; CRCs computed with its rule), on a MemoryPipe.
#include "sdh/sim/dsacon_server.hpp"

#include "sdh/link/dsacon_commands.hpp"
#include "sdh/link/dsacon_frame.hpp"
#include "sdh/link/dsacon_info.hpp"
#include "sdh/link/dsacon_packet.hpp"
#include "sdh/link/memory_channel.hpp"

#include "bytes.hpp"
#include "fake_plants.hpp"

#include <catch2/catch.hpp>

#include <vector>

using namespace sdh::sim;
using namespace sdh::test;
using namespace sdh::dsacon;
using Catch::Detail::Approx;
using sdh::link::MemoryPipe;
using sim_test::FakeTactilePlant;

namespace {

const Bytes kStopPush = hex("aa aa aa 03 03 00 01 00 00 2f 6a");
const Bytes kAckConfigure = hex("aa aa aa 03 02 00 00 00 4b b9");
const Bytes kEsc5n = hex("1b 5b 35 6e");

struct Rig {
  MemoryPipe pipe;
  FakeTactilePlant plant;
  DsaconServer server;
  double now_s = 0.0;

  explicit Rig(DsaconServerConfig config = booted_config()) : server(plant, config) {
    for (std::size_t i = 0; i < kTexelCount; ++i) plant.texels[i] = static_cast<std::uint16_t>(i % 7 == 0 ? 900 : 0);
    plant.timestamp_ms = 1234;
  }
  static DsaconServerConfig booted_config() {
    DsaconServerConfig config;
    config.boot_delay_s = 0.0;
    return config;
  }

  Bytes run(double duration_s) {
    Bytes out;
    const double end_s = now_s + duration_s;
    for (; now_s < end_s; now_s += 0.001) {
      server.poll(now_s, pipe.hand());
      std::array<std::uint8_t, 2048> chunk{};
      while (const std::size_t n = pipe.host().receive(chunk)) out.insert(out.end(), chunk.begin(), chunk.begin() + n);
    }
    return out;
  }
  Bytes exchange(const Bytes& request, double duration_s = 0.02) {
    REQUIRE(pipe.host().send(request) == request.size());
    return run(duration_s);
  }
  Bytes exchange(const RequestPacket& request, double duration_s = 0.02) {
    return exchange(Bytes(request.view().begin(), request.view().end()), duration_s);
  }
};

struct Parsed {
  std::uint8_t command;
  Bytes payload;
};

std::vector<Parsed> packets(const Bytes& bytes) {
  PacketParser parser;
  std::vector<Parsed> out;
  parser.feed(bytes, [&](const Packet& p) { out.push_back({p.command, Bytes(p.payload.begin(), p.payload.end())}); });
  return out;
}

}  // namespace

TEST_CASE("dsacon server powers up with ESC 5n three times and ignores commands while booting") {
  DsaconServerConfig config;
  config.boot_delay_s = 0.5;
  Rig rig(config);
  rig.server.poll(0.0, rig.pipe.hand());  // power-up
  REQUIRE(rig.pipe.host().send(kStopPush) == kStopPush.size());
  CHECK(rig.run(0.4) == concat({kEsc5n, kEsc5n, kEsc5n}));
  CHECK(rig.server.counters().ignored_booting == 1);
  CHECK_FALSE(rig.server.booted());
  rig.run(0.2);
  CHECK(rig.server.booted());
  CHECK(rig.exchange(kStopPush) == kAckConfigure);
  CHECK(rig.server.parser_counters().packets == 2);
  CHECK(rig.server.parser_counters().garbage_bytes == 0);
}

TEST_CASE("dsacon server describes the controller and sensor and the SDH2 matrices") {
  Rig rig;
  rig.run(0.5);  // past the power-up messages
  const Bytes controller = rig.exchange(hex("aa aa aa 01 00 00"));
  REQUIRE(controller.size() == 6 + 18 + 2);
  CHECK(Bytes(controller.begin(), controller.begin() + 6) == hex("aa aa aa 01 12 00"));
  const auto info = decode_controller_info(packets(controller).at(0).payload);
  REQUIRE(info);
  CHECK(info->error_code == 0);
  CHECK(info->sw_version == 0x2900);  // 2.9.0.0: single frames answered as asked
  CHECK((info->status_flags & kStatusOperable) != 0);

  const auto sensor = decode_sensor_info(packets(rig.exchange(hex("aa aa aa 02 00 00"))).at(0).payload);
  REQUIRE(sensor);
  CHECK(sensor->nb_matrices == 6);

  const auto distal = decode_matrix_info(packets(rig.exchange(hex("aa aa aa 0b 01 00 01 ea eb"))).at(0).payload);
  REQUIRE(distal);
  CHECK(distal->texel_width_mm == Approx(3.4));
  CHECK(distal->texel_height_mm == Approx(3.4));
  CHECK(distal->cells_x == 6);
  CHECK(distal->cells_y == 13);
  const auto proximal = decode_matrix_info(packets(rig.exchange(request_matrix_info(4))).at(0).payload);
  REQUIRE(proximal);
  CHECK(proximal->cells_y == 14);
  // There is no seventh matrix: E_INDEX_OUT_OF_BOUNDS (24).
  CHECK(rig.exchange(hex("aa aa aa 0b 01 00 06 0d 9b")) == hex("aa aa aa 0b 02 00 18 00 62 52"));
  // An unknown command: E_CMD_UNKNOWN (13).
  CHECK(rig.exchange(hex("aa aa aa 07 00 00")) == hex("aa aa aa 07 02 00 0d 00 d7 5e"));
}

TEST_CASE("dsacon server pushes about 30 frames a second after the acknowledge") {
  for (const bool rle : {true, false}) {
    Rig rig;
    rig.run(0.5);
    REQUIRE(rig.pipe.host().send(request_configure_acquisition({true, false, rle, 1}).view()) > 0);
    const Bytes out = rig.run(1.0);
    REQUIRE(out.size() >= kAckConfigure.size());
    CHECK(Bytes(out.begin(), out.begin() + kAckConfigure.size()) == kAckConfigure);
    const std::vector<Parsed> got = packets(out);
    REQUIRE(got.size() >= 2);
    CHECK(got.size() - 1 >= 29);
    CHECK(got.size() - 1 <= 31);
    const SensorLayout layout;
    TactileFrame frame;
    REQUIRE(got[1].command == 0x00);
    REQUIRE(decode_frame(got[1].payload, layout, frame) == FrameError::none);
    CHECK(frame.timestamp_ms == 1234);
    CHECK((frame.flags & kFrameFlagRle) == (rle ? kFrameFlagRle : 0));
    CHECK(rig.server.rle() == rle);
    CHECK(frame.texels[0] == 900);
    CHECK(frame.texels[7] == 900);
    CHECK(frame.texels[8] == 0);
    if (!rle) CHECK(got[1].payload.size() == 5 + 2 * 486);
  }
}

TEST_CASE("dsacon server stops pushing and sends single frames when asked") {
  Rig rig;
  rig.run(0.5);
  rig.exchange(request_configure_acquisition({true, false, true, 1}), 0.2);
  CHECK(rig.server.pushing());
  CHECK(rig.exchange(kStopPush, 0.001 * 3).size() >= kAckConfigure.size());
  CHECK_FALSE(rig.server.pushing());
  CHECK(rig.run(0.2).empty());
  // Acquisition on with rate 0: one frame.
  const std::vector<Parsed> single = packets(rig.exchange(request_configure_acquisition({true, false, true, 0}), 0.3));
  REQUIRE(single.size() == 2);
  CHECK(single[1].command == 0x00);
}

TEST_CASE("dsacon server reporting R288 pushes frames when asked for one, as that firmware does") {
  DsaconServerConfig config = Rig::booted_config();
  config.firmware_release = kDsaconRelease288;
  Rig rig(config);
  rig.run(0.5);
  CHECK(packets(rig.exchange(request_configure_acquisition({true, false, true, 0}), 0.5)).size() >= 15);
  CHECK(rig.server.pushing());
}

namespace {

/// A MemoryPipe end whose client can be gone, as a TCP port between two programs.
class Unplugged final : public sdh::link::ByteChannel {
 public:
  explicit Unplugged(sdh::link::ByteChannel& inner) : inner_(inner) {}
  std::size_t receive(std::span<std::uint8_t> bytes) override { return inner_.receive(bytes); }
  std::size_t send(std::span<const std::uint8_t> bytes) override { return connected_ ? inner_.send(bytes) : 0; }
  void service() override {}
  bool connected() const override { return connected_; }
  bool connected_ = true;

 private:
  sdh::link::ByteChannel& inner_;
};

}  // namespace

TEST_CASE("dsacon server pushes no frames while nobody is connected: the next client finds no backlog") {
  // A program killed in push mode leaves the controller pushing. The next one stops it first and
  // SDHLibrary-CPP reads past at most five frames for the acknowledge.
  Rig rig;
  Unplugged line(rig.pipe.hand());
  REQUIRE(rig.pipe.host().send(request_configure_acquisition({true, false, true, 1}).view()) > 0);
  for (int i = 0; i < 100; ++i, rig.now_s += 0.001) rig.server.poll(rig.now_s, line);
  line.connected_ = false;  // the program is gone, the controller still pushing
  for (int i = 0; i < 2000; ++i, rig.now_s += 0.001) rig.server.poll(rig.now_s, line);
  CHECK(rig.server.pushing());
  CHECK(rig.server.counters().frames_unheard >= 55);
  std::array<std::uint8_t, 8192> drain{};
  while (rig.pipe.host().receive(drain) > 0) {
  }
  line.connected_ = true;  // the next program, which stops the pushing first
  REQUIRE(rig.pipe.host().send(kStopPush) == kStopPush.size());
  Bytes got;
  for (int i = 0; i < 50; ++i, rig.now_s += 0.001) {
    rig.server.poll(rig.now_s, line);
    std::array<std::uint8_t, 2048> chunk{};
    while (const std::size_t n = rig.pipe.host().receive(chunk))
      got.insert(got.end(), chunk.begin(), chunk.begin() + n);
  }
  const std::vector<Parsed> replies = packets(got);
  REQUIRE(!replies.empty());
  CHECK(replies.size() <= 2);  // at most the frame that was due as it came, then the acknowledge
  CHECK(replies.back().command == 0x03);
  CHECK_FALSE(rig.server.pushing());
}

TEST_CASE("dsacon server clamps texels to 12 bits") {
  Rig rig;
  rig.plant.texels.fill(5000);
  rig.run(0.5);
  const std::vector<Parsed> got = packets(rig.exchange(request_configure_acquisition({true, false, false, 0}), 0.05));
  REQUIRE(got.size() == 2);
  TactileFrame frame;
  REQUIRE(decode_frame(got[1].payload, SensorLayout{}, frame) == FrameError::none);
  CHECK(frame.texels[100] == 4095);
}

TEST_CASE("dsacon server sets and reads sensitivity and threshold") {
  Rig rig;
  rig.run(0.5);
  const Bytes ack_sensitivity = hex("aa aa aa 0f 02 00 00 00 81 76");
  CHECK(rig.exchange(request_set_sensitivity({{}, 2, 0.8f}).value()) == ack_sensitivity);
  CHECK(rig.server.sensitivity(2) == Approx(0.8));
  CHECK(rig.server.sensitivity(1) == Approx(0.5));
  const auto reading = decode_sensitivity_info(packets(rig.exchange(request_read_sensitivity(2))).at(0).payload);
  REQUIRE(reading);
  CHECK(reading->current == Approx(0.8));
  CHECK(reading->factory == Approx(0.5));
  // All matrices, then back to factory.
  rig.exchange(request_set_sensitivity({{false, true, false}, 0, 0.3f}).value());
  CHECK(rig.server.sensitivity(5) == Approx(0.3));
  rig.exchange(request_set_sensitivity({{false, false, true}, 5, 0.0f}).value());
  CHECK(rig.server.sensitivity(5) == Approx(0.5));
  // A persistent write is not answered.
  CHECK(rig.exchange(request_set_sensitivity({{true, false, false}, 1, 0.9f}).value()).empty());
  CHECK(rig.server.sensitivity(1) == Approx(0.9));

  CHECK(packets(rig.exchange(request_set_threshold({{}, 2, 300}).value())).at(0).payload == hex("00 00"));
  CHECK(rig.server.threshold(2) == 300);
  CHECK(rig.server.threshold(1) == DsaconServerConfig{}.factory_threshold);
  CHECK(rig.exchange(hex("aa aa aa 14 01 00 02 41 e1")) == hex("aa aa aa 14 04 00 00 00 2c 01 e2 9d"));
}

TEST_CASE("dsacon server reads texels below their matrix's threshold as 0, so RLE frames shrink") {
  Rig rig;
  // Matrix 0 (texels 0..83) and matrix 1 (84..161): small readings everywhere, as an unloaded
  // pad's noise, and one loaded texel on each.
  for (std::size_t i = 0; i < 162; ++i) rig.plant.texels[i] = static_cast<std::uint16_t>(10 + i % 5);
  rig.plant.texels[40] = 500;
  rig.plant.texels[100] = 500;
  rig.plant.texels[120] = 250;
  rig.run(0.5);
  const auto first_frame = [&] {
    const std::vector<Parsed> got = packets(rig.exchange(request_configure_acquisition({true, false, true, 1}), 0.1));
    REQUIRE(got.size() >= 2);
    TactileFrame frame;
    REQUIRE(decode_frame(got[1].payload, SensorLayout{}, frame) == FrameError::none);
    rig.exchange(kStopPush, 0.1);
    return std::make_pair(frame, got[1].payload.size());
  };
  // The factory threshold (20) is above the noise: it reads 0, the loaded texels as they are.
  const auto [factory, factory_bytes] = first_frame();
  CHECK(factory.texels[0] == 0);
  CHECK(factory.texels[40] == 500);
  CHECK(factory.texels[84] == 0);
  CHECK(factory.texels[120] == 250);
  // Matrix 1 at 300: its 250 goes too; matrix 0 keeps the factory threshold.
  rig.exchange(request_set_threshold({{}, 1, 300}).value());
  const auto [raised, raised_bytes] = first_frame();
  CHECK(raised.texels[40] == 500);
  CHECK(raised.texels[100] == 500);
  CHECK(raised.texels[120] == 0);
  CHECK(raised_bytes < factory_bytes);
  // Threshold 0 passes everything: the noise breaks every run, and the frame is much longer.
  rig.exchange(request_set_threshold({{false, true, false}, 0, 0}).value());
  const auto [none, none_bytes] = first_frame();
  CHECK(none.texels[0] == 10);
  CHECK(none.texels[121] == 10 + 121 % 5);
  CHECK(none_bytes > factory_bytes + 200);
}

TEST_CASE("dsacon server gives up a command whose bytes stop coming, and takes the next") {
  Rig rig;
  // "stop push mode" with its first length byte lost on the line: it declares 256 bytes of payload.
  Bytes broken = kStopPush;
  broken.erase(broken.begin() + 4);
  CHECK(packets(rig.exchange(broken, 0.2)).empty());
  const std::vector<Parsed> replies = packets(rig.exchange(kStopPush));
  REQUIRE(replies.size() == 1);
  CHECK(replies[0].command == 0x03);
  CHECK(rig.server.parser_counters().truncated == 1);
}

TEST_CASE("dsacon server tactile dropout leaves frames out") {
  SECTION("at random, about the rate asked") {
    DsaconServerConfig config = Rig::booted_config();
    config.frame_drop_probability = 0.5;
    config.frame_drop_seed = 7;
    Rig rig(config);
    rig.run(0.5);
    rig.exchange(request_configure_acquisition({true, false, true, 1}), 4.0);
    const auto& c = rig.server.counters();
    CHECK(c.frames_sent + c.frames_dropped >= 115);
    CHECK(c.frames_dropped >= 40);
    CHECK(c.frames_sent >= 40);
  }
  SECTION("none at all in a blackout window") {
    DsaconServerConfig config = Rig::booted_config();
    config.frame_blackout = {1.0, 1.5};
    Rig rig(config);
    rig.run(0.5);
    rig.exchange(request_configure_acquisition({true, false, true, 1}), 0.5);
    CHECK(packets(rig.run(0.5)).empty());
    CHECK(rig.server.counters().frames_dropped >= 14);
    CHECK(packets(rig.run(0.5)).size() >= 14);
  }
}
