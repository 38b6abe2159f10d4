// SPDX-License-Identifier: Apache-2.0
#pragma once
// Slip seen with what the hand measures: the pads give normal pressure only (no shear), so a slip
// shows as contacts that move on the pads when nothing moved the fingers, as a grasp force that
// falls away on its own, or as contacts that move on the pads unlike the rolling a step has shown.

#include "sdh/tactile.hpp"

#include <array>
#include <cstdint>

namespace sdh {

/// How a slip showed. Stable codes: they appear in telemetry.
enum class SlipKind : std::uint8_t {
  none = 0,
  /// Fingers still, both contacts moved the same way along their pads (towards the tips or the
  /// joints): the object slides along the pads, under its weight as a rule.
  slide = 1,
  /// Fingers still, the contacts moved opposite ways along their pads: the object turns between
  /// the fingers, an object whose weight tips it over.
  tip = 2,
  /// Fingers still, one contact moved (along or across its pad) and the other did not.
  creep = 3,
  /// Fingers still, the grasp force fell by more than the detector's fraction.
  force_drop = 4,
  /// After a turn step, a contact moved along its pad unlike the rolling the previous step showed
  /// (reversed when the sense is): the object did not roll with the fingertips as it did.
  rolling = 5,
};
const char* to_string(SlipKind kind);

struct SlipParams {
  /// With the fingers still, a contact whose barycenter moved this far on its pad (along or
  /// across), since the fingers came to rest or the last detection, is a slip. The barycenter of
  /// a contact at rest wanders by a few tenths of a millimetre from frame to frame (noise, the
  /// texel pitch of 3.4 mm); this sits above it.
  double creep_mm = 0.8;
  /// With the fingers still, a grasp force this fraction below what it was when they came to rest
  /// is a slip: the object left part of the pads.
  double force_drop_fraction = 0.3;
  /// After a step, a contact's motion along its pad this far from the previous step's (reversed
  /// when the sense is) is a slip. A flat side at the friction cone's edge rolls irregularly: on the
  /// emulator the contacts of a prism held in place (its estimate within 0.05° of the truth)
  /// jumped 1.2–1.5 mm from one step's rolling to the next, as the truth's contacts did.
  double rolling_mm = 2.0;
  /// Frames are smoothed (first order, this weight on the newest) before they are compared with
  /// the reference, which is the mean of the first `reference_frames` still frames.
  double smoothing = 0.25;
  int reference_frames = 6;
  /// The joints may move this far from where the watch began (force adjustments of λ move the
  /// proximal joints about 0.4°); farther, the fingers were moved and the watch starts afresh.
  double rest_joint_rad = deg_to_rad(1.0);
};

/// One detection, with its evidence.
struct SlipReport {
  SlipKind kind = SlipKind::none;
  int pad = -1;                      ///< the pad that moved farthest: 0 or 1 (finger 0, finger 2)
  double distance_mm = 0.0;          ///< how far its contact moved on the pad (force_drop: 0)
  double speed_mm_s = 0.0;           ///< distance over the time since the contacts began to move
  double force_drop_n = 0.0;         ///< how far the grasp force fell in that time
  std::array<double, 2> along_mm{};  ///< each contact's motion along its pad (towards the tip +)

  bool detected() const { return kind != SlipKind::none; }
};

/// Watches the contacts while the fingers are still. Fed one call per new tactile frame.
/// Allocation-free; the core owns one.
class SlipDetector {
 public:
  explicit SlipDetector(const SlipParams& params) : params_(params) {}

  /// A new frame taken at `frame_time_s`, both pads in contact, the fingers still since the
  /// reference was taken. The first frames after a reset only take the reference.
  SlipReport observe(double frame_time_s, const std::array<Contact, 2>& contacts);
  /// Forget the reference: contacts lost, grasp ended, or the fingers were moved.
  void reset() {
    reference_count_ = 0;
    frames_judged_ = 0;
  }
  /// How many frames have been judged against the reference since the reset.
  int frames_judged() const { return frames_judged_; }

  /// The rolling test after a step: `moved_mm` is how far each contact moved along its pad over
  /// the step, `expected_mm` the motion a non-slipping object would have given (the previous
  /// step's, reversed when the sense is: both per counter-clockwise step). Not fed when there is
  /// no previous step to compare with.
  SlipReport check_rolling(const std::array<double, 2>& moved_mm, const std::array<double, 2>& expected_mm,
                           double duration_s) const;

 private:
  struct Smoothed {
    std::array<double, 2> along_mm{};
    std::array<double, 2> across_mm{};
    double force_n = 0.0;
  };

  /// The contacts against the reference; kind none when that is no slip (yet).
  SlipReport compare() const;

  SlipParams params_;
  Smoothed now_{};
  Smoothed reference_{};
  /// The last frame whose contacts were within a quarter of creep_mm of the reference: the speed
  /// is reckoned from there, when the slip began, not from when the fingers came to rest.
  double unmoved_time_s_ = 0.0;
  int reference_count_ = 0;  ///< still frames in `reference_` since the reset; whole at reference_frames
  int frames_judged_ = 0;
};

}  // namespace sdh
