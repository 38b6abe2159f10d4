// SPDX-License-Identifier: Apache-2.0
#include "joint_reading_gate.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace sdh::daemon {

std::optional<RejectedReading> JointReadingGate::disagreement(const SdhAxesDeg& reading, double now_s,
                                                              const SdhAxesDeg& earlier, double earlier_s,
                                                              const Motion& motion, bool earlier_believed) {
  const double elapsed_s = std::max(0.0, now_s - earlier_s) + kReadingJitter_s;
  for (int axis = 0; axis < kSdhAxes; ++axis) {
    const double value = reading[axis];
    double travel_deg = kSpeedMargin * motion.speed_deg_s[axis] * elapsed_s;
    if (earlier_believed && motion.from_targets_deg && motion.to_targets_deg) {
      // A finger pressed on an object sits well short of its targets and moves by no more than
      // they do: the grip's small corrections would otherwise let through a reading anywhere
      // between the finger and its targets.
      travel_deg = std::min(travel_deg, std::abs((*motion.to_targets_deg)[axis] - (*motion.from_targets_deg)[axis]) +
                                            kMoveEnvelopeTolerance_deg);
    }
    const double bound_deg = kStillReadingTolerance_deg + travel_deg;
    // Written so that a NaN is never believed.
    if (!(std::abs(value - earlier[axis]) <= bound_deg)) {
      return RejectedReading{RejectedReading::Kind::too_fast, axis, value, earlier[axis], bound_deg, now_s};
    }
    if (motion.from_targets_deg && motion.to_targets_deg) {
      const double from = (*motion.from_targets_deg)[axis];
      const double to = (*motion.to_targets_deg)[axis];
      const double low = std::min({earlier[axis], from, to});
      const double high = std::max({earlier[axis], from, to});
      if (!(value >= low - kMoveEnvelopeTolerance_deg && value <= high + kMoveEnvelopeTolerance_deg)) {
        return RejectedReading{RejectedReading::Kind::off_course, axis, value, value < low ? low : high,
                               kMoveEnvelopeTolerance_deg,        now_s};
      }
    }
  }
  return std::nullopt;
}

bool JointReadingGate::take(const SdhAxesDeg& reading, double now_s, const Motion& motion) {
  bool believed = true;
  if (have_previous_) {
    std::optional<RejectedReading> why;
    if (have_believed_) why = disagreement(reading, now_s, believed_, believed_s_, motion, true);
    // A second opinion only when the reading before was not believed itself: two in a row.
    if (why && !previous_believed_) {
      const std::optional<RejectedReading> with_previous =
          disagreement(reading, now_s, previous_, previous_s_, motion, false);
      if (!with_previous && within_reach(reading, now_s, motion)) why.reset();
    }
    if (why) {
      believed = false;
      last_rejection_ = why;
    }
  }
  previous_ = reading;
  previous_s_ = now_s;
  have_previous_ = true;
  previous_believed_ = believed;
  if (believed) {
    believed_ = reading;
    believed_s_ = now_s;
    have_believed_ = true;
  } else {
    ++rejected_;
  }
  window_bits_ = (window_bits_ << 1) | (believed ? 0u : 1u);
  if (window_fill_ < kRejectionWindow) ++window_fill_;
  return believed;
}

bool JointReadingGate::within_reach(const SdhAxesDeg& reading, double now_s, const Motion& motion) const {
  const double elapsed_s = std::max(0.0, now_s - believed_s_) + kReadingJitter_s;
  for (int axis = 0; axis < kSdhAxes; ++axis) {
    const double limit = motion.limit_speed_deg_s[axis];
    if (limit <= 0.0) continue;
    if (!(std::abs(reading[axis] - believed_[axis]) <= kStillReadingTolerance_deg + kSpeedMargin * limit * elapsed_s)) {
      return false;
    }
  }
  return true;
}

int JointReadingGate::rejected_in_window() const {
  if (window_fill_ < kRejectionWindow) return 0;
  return std::popcount(window_bits_);
}

}  // namespace sdh::daemon
