// SPDX-License-Identifier: Apache-2.0
// The tactile stream the daemon's default configuration asks of the controller, on the emulator:
// measured in lockstep while a grasped object is turned, and with every texel loaded. It must fit
// the real hand's wiring, a 115200-baud RS-232 line, at the controller's 30 frames a second, and
// leave the CAN bus room on this project's CAN extension (README "The tactile stream on its
// link").
#include "control_rig.hpp"
#include "tactile_link.hpp"

#include "sdh/link/memory_channel.hpp"
#include "sdh/sim/dsacon_server.hpp"
#include "sdh/sim/tactile_plant.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cstdint>

using namespace daemon_test;

namespace {

/// 115200 baud 8N1: ten bit times a byte.
constexpr double kSerialBytesPerS = 115200.0 / 10.0;
/// A CAN 2.0A data frame of 8 bytes: 111 bits with the 3 of interframe space, and at most 24
/// stuff bits (one after every 4 equal bits of the 98 from start of frame to CRC): 135. Frames
/// with fewer bytes are counted as full ones, so the load below is an upper bound.
constexpr double kCanFrameBits = 135.0;
constexpr double kCanBitrate = 1e6;
/// The bus budget of issue 13: the SDH2's 1 Mbit/s loaded at most 30%, both streams together.
constexpr double kCanBudget = 0.30;

/// The longest frame packet the line carries 30 times a second.
constexpr double kSerialFrameBytes = kSerialBytesPerS / 30.0;

/// Frames a CAN channel cuts `bytes` sent in `sends` pieces into: at most one short frame a piece.
double can_frames(std::uint64_t bytes, std::uint64_t sends) {
  return static_cast<double>(bytes) / 8.0 + static_cast<double>(sends);
}

struct Window {
  std::uint64_t frames, frame_bytes, joint_bytes, joint_sends;

  static Window of(ControlRig& rig) {
    const auto& tactile = rig.dsacon_server.counters();
    // The joint link both ways: what the daemon sends and what the hand answers.
    const auto& host = rig.sdh2_pipe.host();
    const auto& hand = rig.sdh2_pipe.hand();
    return {tactile.frames_sent, tactile.frame_bytes, host.sent_bytes() + hand.sent_bytes(),
            host.sends() + hand.sends()};
  }
};

/// The worst case for the run-length encoding: every texel of every pad loaded, no two in a row
/// alike.
class EveryTexelLoaded final : public sim::TactilePlant {
 public:
  EveryTexelLoaded() {
    for (std::size_t i = 0; i < texels_.size(); ++i) texels_[i] = static_cast<std::uint16_t>(1000 + (i % 7) * 50);
  }
  std::span<const std::uint16_t, sim::kTexelCount> latest_texels() const override { return texels_; }
  std::uint32_t latest_timestamp_ms() const override { return 0; }

 private:
  std::array<std::uint16_t, sim::kTexelCount> texels_{};
};

}  // namespace

TEST_CASE("with every texel of every pad loaded, the stream the daemon asks for fits 115200 baud") {
  EveryTexelLoaded plant;
  sim::DsaconServerConfig server_config;
  server_config.boot_delay_s = 0.0;
  sim::DsaconServer server(plant, server_config);
  link::MemoryPipe pipe;
  TactileLinkConfig link_config;
  link_config.controller_threshold = DaemonConfig{}.controller_threshold;
  TactileLink link(link_config);
  const auto run = [&](double from_s, double to_s) {
    for (double now_s = from_s; now_s < to_s; now_s += 0.001) {
      server.poll(now_s, pipe.hand());
      link.poll(now_s, pipe.host());
    }
  };
  run(0.0, 3.0);
  REQUIRE(link.phase() == LinkPhase::up);
  CHECK(link.contacts()[0].present);
  const std::uint64_t frames = server.counters().frames_sent;
  const std::uint64_t bytes = server.counters().frame_bytes;
  run(3.0, 5.0);
  // Only the two fingertip pads' 156 texels come, one RLE unit each (2 bytes), behind 23 units of
  // zeros, the timestamp, the flags and the packet's 8 bytes: 371.
  INFO((server.counters().frame_bytes - bytes) / (server.counters().frames_sent - frames) << " bytes a frame");
  CHECK(static_cast<double>(server.counters().largest_frame_bytes) <= kSerialFrameBytes);
  CHECK(static_cast<double>(server.counters().frame_bytes - bytes) / 2.0 <= kSerialBytesPerS);
}

TEST_CASE("a grasp's tactile stream fits 115200 baud at 30 frames/s and the CAN budget") {
  ControlRig rig("wood_cylinder");
  REQUIRE(rig.run_until(20.0, [&] { return rig.control->ready(); }));
  // The daemon set the thresholds: nothing refused, the fingertip pads at its own.
  CHECK(rig.control->tactile_link().client().counters().threshold_refusals == 0);
  CHECK(rig.dsacon_server.threshold(1) == rig.config.controller_threshold);
  CHECK(rig.dsacon_server.threshold(5) == rig.config.controller_threshold);
  CHECK(rig.dsacon_server.threshold(0) == 4095);
  REQUIRE(rig.request(Verb::close).ok);
  REQUIRE(rig.run_until(15.0, [&] { return rig.state() == State::grasp; }));

  // Turning while held: both pads loaded, contacts moving, the joint link at its busiest.
  const Window before = Window::of(rig);
  const double start_s = rig.now_s;
  REQUIRE(rig.request(Verb::ccw, 10).ok);
  rig.run_for(5.0);
  REQUIRE_FALSE(rig.dropped());
  CHECK(rig.telemetry().pad_force_n[0] > 0.5);
  CHECK(rig.telemetry().pad_force_n[1] > 0.5);
  const Window after = Window::of(rig);
  const double duration_s = rig.now_s - start_s;

  const double frames = static_cast<double>(after.frames - before.frames);
  const double frames_per_s = frames / duration_s;
  const double bytes_per_s = static_cast<double>(after.frame_bytes - before.frame_bytes) / duration_s;
  const double tactile_load = can_frames(after.frame_bytes - before.frame_bytes, after.frames - before.frames) *
                              kCanFrameBits / duration_s / kCanBitrate;
  const double joint_load = can_frames(after.joint_bytes - before.joint_bytes, after.joint_sends - before.joint_sends) *
                            kCanFrameBits / duration_s / kCanBitrate;
  INFO("tactile: " << frames_per_s << " frames/s, " << bytes_per_s / frames_per_s << " bytes a frame (largest "
                   << rig.dsacon_server.counters().largest_frame_bytes << "), " << bytes_per_s << " bytes/s; CAN load "
                   << tactile_load * 100 << "% tactile + " << joint_load * 100 << "% joints");
  CHECK(frames_per_s == Catch::Detail::Approx(30.0).margin(1.0));
  CHECK(bytes_per_s <= kSerialBytesPerS);
  CHECK(static_cast<double>(rig.dsacon_server.counters().largest_frame_bytes) <= kSerialFrameBytes);
  CHECK(tactile_load + joint_load <= kCanBudget);
}
