// SPDX-License-Identifier: Apache-2.0
#include "sdh/sim/can_error_window.hpp"

namespace sdh::sim {

CanErrorWindow::CanErrorWindow(CanErrorKind state, TimeWindow window) : window_(window) {
  const bool enters =
      state == CanErrorKind::warning || state == CanErrorKind::passive || state == CanErrorKind::bus_off;
  if (!enters || window.end_s <= window.start_s) return;
  // The states on the way, in the order the error counters reach them.
  for (CanErrorKind on_the_way : {CanErrorKind::warning, CanErrorKind::passive, CanErrorKind::bus_off}) {
    frames_[count_++] = on_the_way;
    if (on_the_way == state) break;
  }
  entering_ = count_;
  frames_[count_++] = state == CanErrorKind::bus_off ? CanErrorKind::restarted : CanErrorKind::active;
}

std::optional<CanErrorKind> CanErrorWindow::due(double now_s) const {
  if (sent_ == count_) return std::nullopt;
  const double at_s = sent_ < entering_ ? window_.start_s : window_.end_s;
  if (now_s < at_s) return std::nullopt;
  return frames_[sent_];
}

}  // namespace sdh::sim
