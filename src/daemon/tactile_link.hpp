// SPDX-License-Identifier: Apache-2.0
#pragma once
// The daemon's side of the DSACON32m tactile controller: the client's bring-up and push-mode
// stream, reduced to what the core feels: the contact on each modelled fingertip pad (SDH2
// fingers 0 and 2, their distal matrices) and when the frame it came from arrived. A failed
// bring-up, a reconnect or a stream gone silent starts the bring-up again, forever: a tactile
// controller that boots late or is power-cycled comes back without a restart of the daemon.
// Only frames the TactileFrameGate believes reach the contacts; the others leave them, and their
// time, as the last believed frame made them.
// Never blocks, never allocates.

#include "joint_link.hpp"
#include "tactile_frame_gate.hpp"

#include "sdh/link/byte_channel.hpp"
#include "sdh/link/dsacon_client.hpp"
#include "sdh/tactile.hpp"

#include <array>
#include <cstdint>

namespace sdh::daemon {

struct TactileLinkConfig {
  dsacon::ClientConfig client{};
  PadLayout distal_pad{};
  TactileCalibration calibration{};
  /// Each fingertip pad's force scale (paper fingers 0 and 1: SDH2 fingers 0 and 2), applied on
  /// top of `calibration` (DaemonConfig::pad_scale).
  std::array<double, kFingers> pad_scale{1.0, 1.0};
  /// Set on the controller at every bring-up for the two fingertip matrices (at most
  /// calibration.contact_threshold: DaemonConfig::controller_threshold); every other matrix gets
  /// the maximum, 4095, which reads 0 short of full scale: no protocol command leaves a matrix
  /// out of the frame, so this is how the stream carries only the pads the daemon reads.
  std::uint16_t controller_threshold = 80;
  /// After the client fails, its bring-up starts again after this.
  double restart_after_s = 1.0;
  /// A stream with no frame for this long starts the bring-up again: over CAN a controller that
  /// was power-cycled leaves no other trace (the bus stays up), and it needs push mode set again.
  double restart_silent_after_s = 2.0;
};

struct TactileLinkCounters {
  std::uint64_t frames = 0;             ///< frames reduced to contacts
  std::uint64_t restarts = 0;           ///< bring-ups started again after a failure or a reconnect
  std::uint64_t layout_mismatches = 0;  ///< streams whose fingertip matrices are not the pad's size
  std::uint64_t invalid_texels = 0;     ///< texels process_pad refused, summed over frames
};

class TactileLink {
 public:
  explicit TactileLink(const TactileLinkConfig& config = {});

  void poll(double now_s, link::ByteChannel& channel);

  /// Up once streaming with the expected layout and a frame has been reduced to contacts: until
  /// then the daemon is not ready for a close, and an operator (or systemd's READY=1) waiting
  /// for both links up would be answered not_ready.
  LinkPhase phase() const;
  /// The contacts of the newest frame (paper fingers 0 and 1) and when it arrived; meaningful once
  /// has_contacts().
  bool has_contacts() const { return has_contacts_; }
  const std::array<Contact, kFingers>& contacts() const { return contacts_; }
  double contacts_s() const { return contacts_s_; }

  const dsacon::Client& client() const { return client_; }
  const TactileLinkCounters& counters() const { return counters_; }
  /// The frames not believed (repeats, timestamps going back, texels out of range).
  const TactileFrameGate& frame_gate() const { return frame_gate_; }

 private:
  bool layout_matches() const;
  void restart();
  void reduce_frame(const dsacon::TactileFrame& frame);

  TactileLinkConfig config_;
  /// `calibration` with each pad's scale applied, made once.
  std::array<TactileCalibration, kFingers> pad_calibration_{};
  dsacon::Client client_;
  bool was_connected_ = false;
  bool ever_connected_ = false;
  double failed_at_s_ = -1.0;  ///< negative: not failed
  bool layout_checked_ = false;
  double streaming_since_s_ = 0.0;  ///< when the stream last (re)started
  bool layout_ok_ = false;
  double last_frame_s_ = -1.0;
  bool has_contacts_ = false;
  std::array<Contact, kFingers> contacts_{};
  double contacts_s_ = 0.0;
  TactileFrameGate frame_gate_;
  TactileLinkCounters counters_{};
};

}  // namespace sdh::daemon
