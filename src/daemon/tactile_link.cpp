// SPDX-License-Identifier: Apache-2.0
#include "tactile_link.hpp"

#include "sdh/sdh_axes.hpp"

namespace sdh::daemon {

namespace {

/// The SDH2 finger (0, 1, 2) that carries the planar model's finger `i`.
constexpr std::size_t sdh2_finger(int i) { return static_cast<std::size_t>((kFingerAxes[i][0] - 1) / 2); }

/// The client's configuration with the thresholds of TactileLinkConfig::controller_threshold.
dsacon::ClientConfig client_config(const TactileLinkConfig& config) {
  dsacon::ClientConfig client = config.client;
  // The pads' texels saturate near 3500, so 4095 keeps an unread matrix at 0 even when loaded.
  std::array<std::uint16_t, dsacon::kMaxMatrices> thresholds{};
  thresholds.fill(kMaxTexelValue);
  for (int i = 0; i < kFingers; ++i)
    thresholds[dsacon::matrix_index(sdh2_finger(i), dsacon::Part::distal)] = config.controller_threshold;
  client.thresholds = thresholds;
  return client;
}

}  // namespace

TactileLink::TactileLink(const TactileLinkConfig& config) : config_(config), client_(client_config(config)) {
  // The scale multiplies the force per count, so the contact threshold (in counts) and the
  // saturation stay the pad's own, and a contact's force, barycenter and area follow as one.
  for (int i = 0; i < kFingers; ++i) {
    pad_calibration_[i] = config.calibration;
    pad_calibration_[i].pressure_n_per_mm2_per_count *= config.pad_scale[i];
  }
}

LinkPhase TactileLink::phase() const {
  if (!was_connected_) return LinkPhase::down;
  const bool streaming = client_.state() == dsacon::ClientState::streaming && layout_ok_;
  return streaming && has_contacts_ ? LinkPhase::up : LinkPhase::bringup;
}

void TactileLink::poll(double now_s, link::ByteChannel& channel) {
  const bool connected = channel.connected();
  if (connected && !was_connected_ && ever_connected_) restart();  // it may have been power-cycled
  was_connected_ = connected;
  ever_connected_ = ever_connected_ || connected;
  if (!connected) return;

  if (client_.state() == dsacon::ClientState::failed) {
    if (failed_at_s_ < 0.0) failed_at_s_ = now_s;
    if (now_s - failed_at_s_ < config_.restart_after_s) return;
    restart();
  }
  if (client_.state() == dsacon::ClientState::streaming &&
      client_.frame_age_s(now_s) > config_.restart_silent_after_s &&
      now_s - streaming_since_s_ > config_.restart_silent_after_s) {
    restart();
  }

  client_.poll(now_s, channel);
  if (client_.state() != dsacon::ClientState::streaming) return;
  if (!layout_checked_) {
    layout_checked_ = true;
    streaming_since_s_ = now_s;
    layout_ok_ = layout_matches();
    if (!layout_ok_) ++counters_.layout_mismatches;
  }
  const dsacon::TactileFrame* frame = client_.latest_frame();
  if (!layout_ok_ || frame == nullptr || client_.frame_received_s() == last_frame_s_) return;
  last_frame_s_ = client_.frame_received_s();
  if (frame_gate_.take(*frame, client_.layout().texel_count(), now_s) != TactileFrameGate::Verdict::believed) return;
  reduce_frame(*frame);
  contacts_s_ = last_frame_s_;
  has_contacts_ = true;
}

void TactileLink::restart() {
  client_.restart();
  ++counters_.restarts;
  failed_at_s_ = -1.0;
  layout_checked_ = false;
  frame_gate_.restart();
}

bool TactileLink::layout_matches() const {
  for (int i = 0; i < kFingers; ++i) {
    const dsacon::MatrixSize size = client_.layout().size(dsacon::matrix_index(sdh2_finger(i), dsacon::Part::distal));
    if (size.cells_x != config_.distal_pad.cols || size.cells_y != config_.distal_pad.rows) return false;
  }
  return true;
}

void TactileLink::reduce_frame(const dsacon::TactileFrame& frame) {
  for (int i = 0; i < kFingers; ++i) {
    const std::size_t matrix = dsacon::matrix_index(sdh2_finger(i), dsacon::Part::distal);
    contacts_[i] =
        process_pad(config_.distal_pad, pad_calibration_[i], dsacon::matrix_texels(frame, client_.layout(), matrix));
    counters_.invalid_texels += static_cast<std::uint64_t>(contacts_[i].invalid);
  }
  ++counters_.frames;
}

}  // namespace sdh::daemon
