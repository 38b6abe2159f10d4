// SPDX-License-Identifier: Apache-2.0
#pragma once
// The emulated DSACON32m tactile controller: answers the host's packets on a ByteChannel and,
// while acquisition runs, pushes the TactilePlant's latest frame about 30 times a second,
// interleaved with the replies as the real controller does. At power-up (the first poll) it
// sends ESC[5n three times and ignores commands for a boot delay (~8 s on a real one).
// No allocation after construction, no exceptions.

#include "sdh/link/byte_channel.hpp"
#include "sdh/link/dsacon_codes.hpp"
#include "sdh/link/dsacon_frame.hpp"
#include "sdh/link/dsacon_info.hpp"
#include "sdh/link/dsacon_packet.hpp"
#include "sdh/sim/delayed_bytes.hpp"
#include "sdh/sim/fault_random.hpp"
#include "sdh/sim/tactile_plant.hpp"

#include <array>
#include <cstdint>

namespace sdh::sim {

constexpr std::size_t kSdh2Matrices = 6;

/// DSACON32m firmware releases the library tells apart: R288, the last of the old numbering,
/// and 2.9.0.0 after it.
constexpr std::uint16_t kDsaconRelease288 = 288;
constexpr std::uint16_t kDsaconRelease2900 = 0x2900;

/// The quirk of controller firmware up to R288 but R269 (SDHLibrary-CPP's `ReadFrame`): asked
/// for a single frame it starts pushing, and the library stops it after the frame. The emulator
/// behaves as the release it reports.
constexpr bool floods_single_frames(std::uint16_t firmware_release) {
  return firmware_release <= kDsaconRelease288 && firmware_release != 269;
}

struct DsaconServerConfig {
  /// From power-up to the first command taken: the real controller needs about 8 s.
  double boot_delay_s = 8.0;
  /// Between the three ESC[5n of the power-up (the emulator's choice: the reference gives no
  /// timing).
  double escape_interval_s = 0.1;
  double reply_latency_s = 0.002;
  /// "The highest possible rate (for now: 30 FPS)".
  double frame_period_s = 1.0 / 30.0;
  /// Identity. The firmware release is what the controller reports as sw_version: up to R288
  /// a plain number, from 2011 on four nibbles (0x2900 is "2.9.0.0", the release that fixed
  /// single frames; SDHLibrary-CPP's bug 996 and 703). The serial numbers are the emulator's own.
  std::uint32_t controller_serial = 1;
  std::uint16_t firmware_release = kDsaconRelease2900;
  std::uint32_t sensor_serial = 1;
  /// The SDH2's pads: 3.4 mm texels, full scale 4095 (12 bits).
  float texel_size_mm = 3.4f;
  float fullscale = 4095.0f;
  float factory_sensitivity = 0.5f;
  /// Texels below a matrix's threshold read 0. The reference gives no factory value; the
  /// emulator's sits at five σ of its pads' no-load noise (TactileConfig::noise_counts, 4), so
  /// that an unloaded pad reads 0 as the reference says real pads do, and RLE compresses it.
  std::uint16_t factory_threshold = 20;
  /// A command whose bytes stop coming for this long is given up (the emulator's receiver has an
  /// inter-byte timeout; the reference gives none): a length field damaged on the line would
  /// otherwise hold every later command back until that many bytes had come, and a client's
  /// bring-up sends a few bytes a second.
  double command_gap_timeout_s = 0.05;
  /// Tactile dropout: pushed frames that are not sent, at random (seeded) and in a window.
  double frame_drop_probability = 0.0;
  std::uint64_t frame_drop_seed = 1;
  TimeWindow frame_blackout{};
};

struct DsaconServerCounters {
  std::uint64_t packets = 0;          ///< requests taken (after the boot delay)
  std::uint64_t ignored_booting = 0;  ///< requests that arrived while booting
  std::uint64_t replies = 0;
  std::uint64_t error_replies = 0;  ///< acknowledges with an error code
  std::uint64_t frames_sent = 0;
  std::uint64_t frame_bytes = 0;          ///< of the frames sent, packets whole (preamble to CRC)
  std::uint64_t largest_frame_bytes = 0;  ///< the longest frame packet sent
  std::uint64_t frames_dropped = 0;       ///< by the dropout fault
  std::uint64_t frames_overrun = 0;       ///< no room to queue the frame: the host is not reading
  std::uint64_t frames_unheard = 0;       ///< due while nobody was connected: not sent
};

class DsaconServer {
 public:
  /// `plant` must outlive the server.
  DsaconServer(const TactilePlant& plant, const DsaconServerConfig& config = {});

  /// One tick on a monotonic clock; the first call is power-up. The caller services the channel.
  void poll(double now_s, link::ByteChannel& channel);

  bool booted() const { return booted_; }
  bool pushing() const { return pushing_; }
  bool rle() const { return rle_; }
  float sensitivity(std::size_t matrix) const { return sensitivity_[matrix]; }
  std::uint16_t threshold(std::size_t matrix) const { return threshold_[matrix]; }
  const DsaconServerCounters& counters() const { return counters_; }
  /// Replaces the window without pushed frames, e.g. to open one now until further notice.
  void set_frame_blackout(TimeWindow window) { config_.frame_blackout = window; }
  const TimeWindow& frame_blackout() const { return config_.frame_blackout; }
  const dsacon::ParserCounters& parser_counters() const { return parser_.counters(); }

 private:
  void power_up(double now_s);
  void handle(const dsacon::Packet& packet, double now_s);
  void configure(std::span<const std::uint8_t> payload, double now_s);
  void set_sensitivity(std::span<const std::uint8_t> payload, double now_s);
  void set_threshold(std::span<const std::uint8_t> payload, double now_s);
  void reply(std::uint8_t command, std::span<const std::uint8_t> payload, double now_s);
  void acknowledge(std::uint8_t command, dsacon::ErrorCode code, double now_s);
  void push_frame(double now_s);
  void apply_thresholds();
  dsacon::ControllerInfo controller_info() const;
  dsacon::MatrixInfo matrix_info(std::size_t matrix) const;

  const TactilePlant& plant_;
  DsaconServerConfig config_;
  dsacon::PacketParser parser_;
  DelayedBytes out_;
  FaultRandom drop_random_;

  bool powered_ = false;
  bool booted_ = false;
  double power_up_s_ = 0.0;
  int escapes_sent_ = 0;
  double last_due_s_ = 0.0;
  double last_receive_s_ = 0.0;  ///< when the last byte from the client came

  bool pushing_ = false;
  bool rle_ = false;
  bool single_frame_ = false;  ///< one frame owed (acquisition on, rate 0, or single shot)
  double next_frame_s_ = 0.0;
  std::array<float, kSdh2Matrices> sensitivity_{};
  std::array<std::uint16_t, kSdh2Matrices> threshold_{};

  std::array<std::uint16_t, kTexelCount> texels_{};
  std::array<std::uint8_t, dsacon::kMaxPayloadBytes> payload_{};
  std::array<std::uint8_t, dsacon::kMaxPacketBytes> packet_{};
  DsaconServerCounters counters_{};
};

}  // namespace sdh::sim
