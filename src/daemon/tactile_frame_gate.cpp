// SPDX-License-Identifier: Apache-2.0
#include "tactile_frame_gate.hpp"

#include <bit>

namespace sdh::daemon {

static_assert(kTactileRejectionWindow <= 32, "the window is a 32-bit mask");

TactileFrameGate::Verdict TactileFrameGate::take(const dsacon::TactileFrame& frame, std::size_t texel_count,
                                                 double now_s) {
  if (have_believed_) {
    // The controller's clock wraps at 2^32 ms (49 days): its difference, read as signed, says which
    // of two stamps is later.
    const auto ahead_ms = static_cast<std::int32_t>(frame.timestamp_ms - believed_timestamp_ms_);
    if (ahead_ms == 0) {
      ++repeated_;
      return Verdict::repeated;
    }
    if (ahead_ms < 0) {
      last_rejection_ =
          RejectedFrame{RejectedFrame::Kind::backwards, frame.timestamp_ms, believed_timestamp_ms_, 0, 0, now_s};
      count(true);
      return Verdict::rejected;
    }
  }
  const std::size_t n = texel_count < frame.texels.size() ? texel_count : frame.texels.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (frame.texels[i] > dsacon::kMaxFrameTexelValue) {
      last_rejection_ = RejectedFrame{RejectedFrame::Kind::texel_out_of_range,
                                      frame.timestamp_ms,
                                      believed_timestamp_ms_,
                                      i,
                                      frame.texels[i],
                                      now_s};
      count(true);
      return Verdict::rejected;
    }
  }
  believed_timestamp_ms_ = frame.timestamp_ms;
  have_believed_ = true;
  count(false);
  return Verdict::believed;
}

void TactileFrameGate::count(bool rejected) {
  if (rejected) ++rejected_;
  window_bits_ = (window_bits_ << 1) | (rejected ? 1u : 0u);
  if (window_fill_ < kTactileRejectionWindow) ++window_fill_;
}

int TactileFrameGate::rejected_in_window() const {
  if (window_fill_ < kTactileRejectionWindow) return 0;
  return std::popcount(window_bits_);
}

}  // namespace sdh::daemon
