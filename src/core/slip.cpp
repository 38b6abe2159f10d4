// SPDX-License-Identifier: Apache-2.0
#include "sdh/slip.hpp"

#include <algorithm>
#include <cmath>

namespace sdh {

namespace {

template <typename T>
void blend(T& into, const T& frame, double weight) {
  for (int i = 0; i < 2; ++i) {
    into.along_mm[i] += weight * (frame.along_mm[i] - into.along_mm[i]);
    into.across_mm[i] += weight * (frame.across_mm[i] - into.across_mm[i]);
  }
  into.force_n += weight * (frame.force_n - into.force_n);
}

}  // namespace

const char* to_string(SlipKind kind) {
  switch (kind) {
    case SlipKind::none: return "none";
    case SlipKind::slide: return "slide";
    case SlipKind::tip: return "tip";
    case SlipKind::creep: return "creep";
    case SlipKind::force_drop: return "force_drop";
    case SlipKind::rolling: return "rolling";
  }
  return "?";
}

SlipReport SlipDetector::observe(double frame_time_s, const std::array<Contact, 2>& contacts) {
  Smoothed frame;
  for (int i = 0; i < 2; ++i) {
    frame.along_mm[i] = contacts[i].along_mm;
    frame.across_mm[i] = contacts[i].across_mm;
  }
  frame.force_n = 0.5 * (contacts[0].force_n + contacts[1].force_n);
  if (reference_count_ < params_.reference_frames) {
    // The reference is the mean of the first still frames: one frame alone carries its noise
    // into every comparison after it.
    const double w = 1.0 / (reference_count_ + 1);
    blend(reference_, frame, w);
    now_ = reference_;
    unmoved_time_s_ = frame_time_s;
    ++reference_count_;
    return {};
  }
  blend(now_, frame, params_.smoothing);
  ++frames_judged_;
  SlipReport report = compare();
  if (report.detected()) {
    if (report.kind != SlipKind::force_drop) {
      report.speed_mm_s = report.distance_mm / std::max(frame_time_s - unmoved_time_s_, 1e-3);
    }
    // A creep that goes on is reported again each time it has gone another creep_mm.
    reference_ = now_;
    unmoved_time_s_ = frame_time_s;
  } else if (report.distance_mm <= 0.25 * params_.creep_mm) {
    unmoved_time_s_ = frame_time_s;
  }
  return report;
}

SlipReport SlipDetector::compare() const {
  SlipReport r;
  std::array<double, 2> moved{};
  for (int i = 0; i < 2; ++i) {
    r.along_mm[i] = now_.along_mm[i] - reference_.along_mm[i];
    moved[i] = std::hypot(r.along_mm[i], now_.across_mm[i] - reference_.across_mm[i]);
  }
  r.pad = moved[1] > moved[0] ? 1 : 0;
  r.distance_mm = moved[static_cast<std::size_t>(r.pad)];
  r.force_drop_n = reference_.force_n - now_.force_n;

  if (r.distance_mm > params_.creep_mm) {
    // Mostly along the pads, and the two contacts together (common) or against each other
    // (differential), the one twice the other: the object as a whole moves between the fingers.
    const double common = std::abs(r.along_mm[0] + r.along_mm[1]);
    const double differential = std::abs(r.along_mm[0] - r.along_mm[1]);
    const bool along = std::max(std::abs(r.along_mm[0]), std::abs(r.along_mm[1])) >= 0.5 * r.distance_mm;
    if (along && common >= 2.0 * differential)
      r.kind = SlipKind::slide;
    else if (along && differential >= 2.0 * common)
      r.kind = SlipKind::tip;
    else
      r.kind = SlipKind::creep;
    return r;
  }
  if (r.force_drop_n > params_.force_drop_fraction * reference_.force_n) r.kind = SlipKind::force_drop;
  return r;  // kind none: nothing yet, but the caller sees how far the contacts went
}

SlipReport SlipDetector::check_rolling(const std::array<double, 2>& moved_mm, const std::array<double, 2>& expected_mm,
                                       double duration_s) const {
  SlipReport r;
  std::array<double, 2> off{};
  for (int i = 0; i < 2; ++i) {
    off[i] = std::abs(moved_mm[i] - expected_mm[i]);
    r.along_mm[i] = moved_mm[i] - expected_mm[i];
  }
  // Either contact: both off the same way is the object sliding along the pads; one alone is, by
  // the emulator's truth, mostly a flat side rocking where it meets the pad's flat part (its
  // barycenter jumps 2–3 mm with a fraction of a degree of tilt). That is no slip yet, but it makes
  // the next step's rolling, and so its friction check, a guess: grip harder and wait all the same.
  r.pad = off[1] > off[0] ? 1 : 0;
  r.distance_mm = off[static_cast<std::size_t>(r.pad)];
  if (r.distance_mm <= params_.rolling_mm) return {};
  r.kind = SlipKind::rolling;
  r.speed_mm_s = r.distance_mm / std::max(duration_s, 1e-3);
  return r;
}

}  // namespace sdh
