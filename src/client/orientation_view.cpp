// SPDX-License-Identifier: Apache-2.0
#include "orientation_view.hpp"

#include <cmath>

namespace sdh::client {

namespace {

template <std::size_t N>
bool within(const std::optional<std::array<double, N>>& a, const std::optional<std::array<double, N>>& b,
            double tolerance) {
  if (!a || !b) return false;
  for (std::size_t i = 0; i < N; ++i) {
    // NaN (no reading) compares false: a grasp that cannot be compared is not the same one.
    if (!(std::abs((*a)[i] - (*b)[i]) <= tolerance)) return false;
  }
  return true;
}

bool grasped(const TelemetryRecord& r) { return r.grasped.value_or(false); }

/// A daemon that started since `before`: its tick and clock count from its own start.
bool restarted_since(const TelemetryRecord& before, const TelemetryRecord& now) {
  return (now.tick && before.tick && *now.tick < *before.tick) ||
         (now.time_s && before.time_s && *now.time_s < *before.time_s);
}

/// A clear took the latched faults away, and with them the core.
bool cleared_since(const TelemetryRecord& before, const TelemetryRecord& now) {
  return before.faults && !before.faults->empty() && now.faults && now.faults->empty();
}

}  // namespace

void OrientationView::on_record(const TelemetryRecord& record) {
  if (latest_) {
    const bool restart = restarted_since(*latest_, record);
    if ((restart || cleared_since(*latest_, record)) && grasped(*latest_) && !pending_) {
      pending_ = restart ? Cause::restart : Cause::clear;
      held_before_ = latest_;
      shown_before_ = shown();
      forget();
      // A clear's new core takes the grasp over in the same tick; a restarted daemon's once its
      // links are up.
      note_ = restart ? "daemon restarted: grasp not yet taken over" : "";
    } else if (grasped(*latest_) && !grasped(record) && !pending_) {
      forget();  // the grasp is over; the next one has a reference of its own
    }
  }
  // An operator's close or open while the new core had no grasp starts anew.
  if (pending_ && (record.state == "close" || record.state == "open")) {
    pending_.reset();
    forget();
  }
  latest_ = record;
  if (pending_ && grasped(record)) take_over(record);
}

void OrientationView::take_over(const TelemetryRecord& record) {
  const bool same = within(record.contact_along_mm, held_before_->contact_along_mm, kSameContact_mm) &&
                    within(record.joints_deg, held_before_->joints_deg, kSameJoint_deg);
  const bool clear = *pending_ == Cause::clear;
  if (same && shown_before_.deg) {
    carried_deg_ = *shown_before_.deg - record.orientation_deg.value_or(0.0);
    carried_uncertainty_deg_ = shown_before_.uncertainty_deg.value_or(0.0);
    carried_untrusted_ = !shown_before_.trusted;
    note_ = clear ? "carried over the clear" : "carried over a daemon restart";
    restarted_ = false;
  } else {
    carried_deg_ = 0.0;
    carried_uncertainty_deg_ = 0.0;
    carried_untrusted_ = false;
    note_ = clear ? "restarted at 0: grasp moved at the clear" : "restarted at 0: grasp moved at the restart";
    restarted_ = true;
  }
  pending_.reset();
  held_before_.reset();
}

void OrientationView::forget() {
  carried_deg_ = 0.0;
  carried_uncertainty_deg_ = 0.0;
  carried_untrusted_ = false;
  note_.clear();
  restarted_ = false;
}

OrientationShown OrientationView::shown() const {
  OrientationShown s;
  if (!latest_) return s;
  const TelemetryRecord& r = *latest_;
  if (r.orientation_deg) s.deg = *r.orientation_deg + carried_deg_;
  if (r.orientation_uncertainty_deg) s.uncertainty_deg = *r.orientation_uncertainty_deg + carried_uncertainty_deg_;
  s.trusted = r.orientation_trusted.value_or(true) && !carried_untrusted_;
  s.note = note_;
  s.restarted = restarted_;
  return s;
}

}  // namespace sdh::client
