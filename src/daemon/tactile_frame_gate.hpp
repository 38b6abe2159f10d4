// SPDX-License-Identifier: Apache-2.0
#pragma once
// Which tactile frames the daemon believes. A DSACON32m frame carries a CRC16, so bytes damaged on
// the way never parse; what a CRC cannot tell is a frame that is no news, or one the controller
// cannot have measured:
// - a timestamp the last frame believed had already (the same acquisition sent again): not new
//   information, skipped and counted, neither believed as fresh nor held against the link;
// - a timestamp before it (out of order, or the controller's clock started again behind the
//   link's back): rejected;
// - a texel above the 12 bits its converter gives: the frame is not what the pads felt, rejected.
// Nothing bounds how much a pad's force or contact may change from one frame to the next: an
// object that slips or is let go moves or ends its contact within one 33 ms frame, and the core's
// slip detection must see exactly that. Allocation-free.

#include "sdh/link/dsacon_frame.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>

namespace sdh::daemon {

/// Over this many frames (about a second's at 30 a second), more than half rejected is a
/// controller or link not to trust (Fault::tactile_frames_implausible).
constexpr int kTactileRejectionWindow = 32;

/// The last frame that was not believed, for the operator's evidence.
struct RejectedFrame {
  enum class Kind : std::uint8_t {
    backwards,           ///< its timestamp is before the last believed one's
    texel_out_of_range,  ///< a texel above the converter's 12 bits
  };
  Kind kind = Kind::backwards;
  std::uint32_t timestamp_ms = 0;
  std::uint32_t previous_timestamp_ms = 0;  ///< the last believed frame's
  std::size_t texel = 0;                    ///< texel_out_of_range: the first such, and its value
  std::uint16_t value = 0;
  double at_s = 0.0;
};

class TactileFrameGate {
 public:
  enum class Verdict : std::uint8_t { believed, repeated, rejected };

  /// A new stream: the controller's clock may have started again, so the next frame is believed
  /// on its own timestamp.
  void restart() { have_believed_ = false; }

  /// Judges `frame`, arrived at `now_s`, whose first `texel_count` texels are the layout's.
  Verdict take(const dsacon::TactileFrame& frame, std::size_t texel_count, double now_s);

  std::uint64_t rejected() const { return rejected_; }
  std::uint64_t repeated() const { return repeated_; }
  /// Frames rejected among the last kTactileRejectionWindow judged (repeats not among them);
  /// zero until that many have come.
  int rejected_in_window() const;
  const std::optional<RejectedFrame>& last_rejection() const { return last_rejection_; }

 private:
  void count(bool rejected);

  std::uint32_t believed_timestamp_ms_ = 0;
  bool have_believed_ = false;
  std::uint64_t rejected_ = 0;
  std::uint64_t repeated_ = 0;
  std::uint32_t window_bits_ = 0;  ///< bit i: the i-th latest frame judged was rejected
  int window_fill_ = 0;
  std::optional<RejectedFrame> last_rejection_;
};

}  // namespace sdh::daemon
