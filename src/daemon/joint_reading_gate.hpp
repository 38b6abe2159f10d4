// SPDX-License-Identifier: Apache-2.0
#pragma once
// Which joint readings the daemon believes. The SDH2's binary protocol carries no checksum on CAN
// or TCP, so a reply with a damaged or shifted byte parses as a reading of angles the hand never
// had: one came back with its values moved by one axis, and the orientation estimate jumped 4.5°
// and stayed there while the object had not moved. A reading is believed when it agrees with the
// last one believed, or with the one just before it when that one was not believed (two readings
// in a row that agree are the hand, after a gap or a move the gate did not follow, if it can have
// got there from the last believed at its fastest). Agreeing means every axis
// within what it can have moved between the two: at the speed the daemon set for its moves while
// one may be under way, and no further than between where it was and where it was told to go (the
// ramp profile does not overshoot), and since the last believed reading by no more than its
// targets moved; still otherwise. A damaged reading is never believed unless
// its damage is within those bounds: at rest a twentieth of a degree. Allocation-free.

#include "sdh/sdh_axes.hpp"

#include <cstdint>
#include <optional>

namespace sdh::daemon {

/// Readings of one still hand differ by less than this (the SDH2's encoders resolve far finer;
/// the emulator's readings do not move at all), and a joint wrong by this much moves a contact
/// by well under a tenth of a millimetre, too little to turn the estimate by 0.1°.
constexpr double kStillReadingTolerance_deg = 0.05;
/// A reading's time is when its reply arrived; the hand sampled it up to a few milliseconds
/// before, differently for each reply.
constexpr double kReadingJitter_s = 0.01;
/// Margin on the speed of a move: the ramp profile never exceeds the set velocity, but the
/// speed the daemon asks for is not the speed a hand was ever measured at.
constexpr double kSpeedMargin = 1.25;
/// How far outside the way of a move an axis may be read: a finger on the object is pushed back
/// a little as the grip settles.
constexpr double kMoveEnvelopeTolerance_deg = 0.2;
/// Over this many readings (about a second's), more than half rejected is a link too damaged to
/// trust (Fault::joint_readings_implausible). A reply in ten damaged rejects one in ten.
constexpr int kRejectionWindow = 64;

/// The last reading that was not believed, for the operator's evidence.
struct RejectedReading {
  enum class Kind : std::uint8_t {
    too_fast,    ///< further from the reading before it than the axis could have moved
    off_course,  ///< outside the way of the move under way
  };
  Kind kind = Kind::too_fast;
  int axis = 0;  ///< the first axis (0–6) that disagreed
  double value_deg = 0.0;
  double reference_deg = 0.0;  ///< too_fast: the reading before; off_course: the way's nearer end
  double bound_deg = 0.0;      ///< how far from the reference the axis could be
  double at_s = 0.0;
};

class JointReadingGate {
 public:
  /// Forgets the readings before: the next one is believed on its own, as at bring-up, where
  /// there is nothing to compare it with.
  void restart() { have_previous_ = have_believed_ = false; }

  /// What the hand may be doing when a reading comes: how fast each axis may be moving (zero when
  /// it is still), and while it moves, the targets it was moving to and those it moves to now.
  struct Motion {
    SdhAxesDeg speed_deg_s{};
    const SdhAxesDeg* from_targets_deg = nullptr;  ///< null: the hand is still
    const SdhAxesDeg* to_targets_deg = nullptr;
    /// The fastest each axis can move at all (the firmware's `vlim`), still or not; zero: not known.
    /// Two readings in a row that agree are believed only within its reach of the last believed:
    /// two replies damaged alike (a byte shifted into the next axis's value of a still hand) agree
    /// with each other, and had moved the estimate 4.6°.
    SdhAxesDeg limit_speed_deg_s{};
  };

  /// Whether to believe `reading`, which arrived at `now_s`.
  bool take(const SdhAxesDeg& reading, double now_s, const Motion& motion);

  std::uint64_t rejected() const { return rejected_; }
  /// Readings rejected among the last kRejectionWindow; zero until that many have come.
  int rejected_in_window() const;
  const std::optional<RejectedReading>& last_rejection() const { return last_rejection_; }

 private:
  /// Why `reading` is not to be believed, if it is not.
  /// Why `reading` at `now_s` does not agree with `earlier` taken at `earlier_s`, if it does not.
  /// A reading agrees with the last believed one only by moving no more than the targets did.
  static std::optional<RejectedReading> disagreement(const SdhAxesDeg& reading, double now_s, const SdhAxesDeg& earlier,
                                                     double earlier_s, const Motion& motion, bool earlier_believed);
  /// Whether the hand can have gone from the last believed reading to `reading` by `now_s`.
  bool within_reach(const SdhAxesDeg& reading, double now_s, const Motion& motion) const;

  SdhAxesDeg previous_{};
  SdhAxesDeg believed_{};
  double believed_s_ = 0.0;
  bool have_believed_ = false;
  double previous_s_ = 0.0;
  bool have_previous_ = false;
  bool previous_believed_ = false;
  std::uint64_t rejected_ = 0;
  std::uint64_t window_bits_ = 0;  ///< bit i: the i-th latest reading was rejected
  int window_fill_ = 0;
  std::optional<RejectedReading> last_rejection_;
};

}  // namespace sdh::daemon
