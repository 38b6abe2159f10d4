// SPDX-License-Identifier: Apache-2.0
#pragma once
// A CAN bus fault over a time window, as the error frames a controller's driver reports: on the
// way in, one frame per state it passes (warning, then passive, then bus-off, as its error
// counters climb), and on the way out the frame that ends it (back to error active, or restarted
// after bus-off). Says which frame is due; the caller writes it with a CanErrorInjector and
// marks it sent, so a frame the kernel refused is due again at the next poll.

#include "sdh/sim/can_error_injector.hpp"
#include "sdh/sim/fault_random.hpp"

#include <array>
#include <optional>

namespace sdh::sim {

class CanErrorWindow {
 public:
  /// Entering `state` (warning, passive or bus_off) at window.start_s and leaving it at
  /// window.end_s. Any other state, or an empty window, makes a schedule with no frames.
  CanErrorWindow(CanErrorKind state, TimeWindow window);

  /// The next frame, once its time (on the caller's clock) has come.
  std::optional<CanErrorKind> due(double now_s) const;
  /// The frame due() named has been written.
  void sent() { ++sent_; }
  /// Every frame of the window written.
  bool done() const { return sent_ == count_; }

 private:
  std::array<CanErrorKind, 4> frames_{};
  int count_ = 0;
  int entering_ = 0;  ///< frames_[0, entering_) are due at the start, the rest at the end
  int sent_ = 0;
  TimeWindow window_;
};

}  // namespace sdh::sim
