// SPDX-License-Identifier: Apache-2.0
#pragma once
// Turns the frames on an SDH2's CAN bus into the protocol messages they carry, as text: the
// joint controller's requests and replies, and the tactile controller's, on their ID pairs.

#include "candump_log.hpp"

#include "sdh/link/can_byte_channel.hpp"
#include "sdh/link/dsacon_frame.hpp"
#include "sdh/link/dsacon_packet.hpp"
#include "sdh/link/sdh2_hand_parser.hpp"
#include "sdh/link/sdh2_parser.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace sdh::tools {

struct DecodedMessage {
  double time_s;       ///< of the frame that completed the message
  const char* stream;  ///< "host>hand", "hand>host", "host>tactile", "tactile>host", "other"
  std::string text;
};

class BusDecoder {
 public:
  BusDecoder(link::CanStreamIds joints, link::CanStreamIds tactile) : joints_(joints), tactile_(tactile) {}

  /// Appends the messages this frame completes to `out`.
  void add(const LoggedFrame& logged, std::vector<DecodedMessage>& out);

  /// What was seen and what was wrong, a line per stream.
  std::vector<std::string> summary() const;

 private:
  void requests_to_hand(double t, std::vector<DecodedMessage>& out);
  void replies_to_host(double t, std::vector<DecodedMessage>& out);
  void tactile_packets(double t, bool to_host, std::vector<DecodedMessage>& out);

  link::CanStreamIds joints_;
  link::CanStreamIds tactile_;
  sdh2::RequestParser joint_requests_;
  sdh2::ReplyParser joint_replies_;
  dsacon::PacketParser tactile_requests_;
  dsacon::PacketParser tactile_replies_;
  dsacon::SensorLayout layout_{};
  dsacon::TactileFrame frame_{};
  std::uint64_t other_frames_ = 0;
  std::uint64_t tactile_frames_ = 0;
  std::uint64_t invalid_tactile_frames_ = 0;
};

}  // namespace sdh::tools
