// SPDX-License-Identifier: Apache-2.0
#include "pad_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace sdh::client {

namespace {

std::string fixed(double v, int decimals) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

}  // namespace

PadCalibration::PadCalibration(const PadCalibrationRequest& request)
    : request_(request), pad_(request.finger == 2 ? 1 : 0) {}

bool PadCalibration::refuse(std::string reason) {
  refusal_ = std::move(reason);
  done_ = true;
  return false;
}

bool PadCalibration::add(const TelemetryRecord& r) {
  if (done_) return false;
  if (!r.pad_force_n || !r.pad_scale || !r.time_s) {
    return refuse("the daemon's telemetry has no pad_scale: it is older than this client; update sdh-teleopd");
  }
  if (r.tactile_link && *r.tactile_link != "up") {
    return refuse("the tactile link is " + *r.tactile_link +
                  ", not up: wait until `sdh-teleop status` shows links=…,up and the journal no tactile fault");
  }
  if (r.faults && std::find(r.faults->begin(), r.faults->end(), "tactile_stale") != r.faults->end()) {
    return refuse("tactile_stale is latched: the pads' readings are old; `sdh-teleop clear` once frames come");
  }
  if ((r.grasped && *r.grasped) || (r.state && *r.state != "init")) {
    return refuse("the hand is " + (r.state ? "in state " + *r.state : std::string("holding an object")) +
                  ": open it (`sdh-teleop open`), take the object out and lay the hand with the pad facing up");
  }
  const double time_s = *r.time_s;
  if (!first_time_s_) first_time_s_ = time_s;
  scale_ = *r.pad_scale;
  const double force_n = (*r.pad_force_n)[pad_];
  ++readings_;
  last_time_s_ = time_s;
  if (!(force_n > 0.0)) {
    ++without_contact_;
  } else {
    sum_n_ += force_n;
    sum_sq_n_ += force_n * force_n;
  }
  if (r.pad_saturated) max_saturated_ = std::max(max_saturated_, static_cast<int>((*r.pad_saturated)[pad_]));
  if (time_s - *first_time_s_ >= request_.seconds - 1e-9) done_ = true;
  return !done_;
}

PadCalibrationResult PadCalibration::result() const {
  PadCalibrationResult out;
  out.readings = readings_;
  out.span_s = first_time_s_ ? last_time_s_ - *first_time_s_ : 0.0;
  out.expected_n = request_.mass_g * 1e-3 * kStandardGravity_m_s2;
  out.old_scale = scale_[pad_];
  out.pad_scale = scale_;
  const std::string pad = "finger " + std::to_string(request_.finger) + "'s pad";
  if (!refusal_.empty()) {
    out.error = refusal_;
    return out;
  }
  if (!done_ || readings_ < 2) {
    out.error = "not enough readings: " + std::to_string(readings_) + " over " + fixed(out.span_s, 2) + " s of the " +
                fixed(request_.seconds, 1) + " s asked for";
    return out;
  }
  if (without_contact_ > 0) {
    out.error = pad + " felt nothing in " + std::to_string(without_contact_) + " of " + std::to_string(readings_) +
                " readings: is the weight on it, resting on its flat part near the joint end, and heavy enough " +
                "(its force above the pad's min_contact_force_n)?";
    return out;
  }
  const double n = readings_;
  out.mean_n = sum_n_ / n;
  const double variance = std::max(0.0, sum_sq_n_ / n - out.mean_n * out.mean_n);
  out.spread = std::sqrt(variance) / out.mean_n;
  if (max_saturated_ > 0) {
    out.error = pad + " had " + std::to_string(max_saturated_) +
                " saturated texel(s): it reads low. Use a lighter weight, or one with a wider flat base";
    return out;
  }
  if (out.spread > kMaxSpread) {
    out.error = pad + "'s reading varied by " + fixed(100.0 * out.spread, 1) + "% (more than " +
                fixed(100.0 * kMaxSpread, 0) + "%): the weight or the hand moved; keep both still and run it again";
    return out;
  }
  out.scale = out.expected_n / (out.mean_n / out.old_scale);
  if (out.scale < kMinPadScale || out.scale > kMaxPadScale) {
    out.error = "the scale would be " + fixed(out.scale, 3) + ", outside the " + fixed(kMinPadScale, 2) + "-" +
                fixed(kMaxPadScale, 0) + " the configuration accepts: check the mass given, that the weight rests on " +
                pad + " alone, and the pad itself";
    return out;
  }
  out.pad_scale[pad_] = out.scale;
  return out;
}

std::string pad_scale_line(const std::array<double, 2>& pad_scale) {
  return "pad_scale = [" + fixed(pad_scale[0], 3) + ", " + fixed(pad_scale[1], 3) + "]";
}

std::string describe(const PadCalibrationRequest& request, const PadCalibrationResult& r) {
  std::string s = "finger " + std::to_string(request.finger) + "'s pad: " + fixed(r.mean_n, 3) + " N over " +
                  fixed(r.span_s, 1) + " s (" + std::to_string(r.readings) + " readings, spread " +
                  fixed(100.0 * r.spread, 1) + "%) read with scale " + fixed(r.old_scale, 3) + "; " +
                  fixed(request.mass_g, 1) + " g weighs " + fixed(r.expected_n, 3) + " N\n";
  s += "scale " + fixed(r.scale, 3) + " (was " + fixed(r.old_scale, 3) + ")\n";
  s += "in the daemon's configuration (/etc/sdh-teleop/sdh-teleopd.toml), under [tactile], then "
       "`sudo systemctl restart sdh-teleopd`:\n";
  s += pad_scale_line(r.pad_scale) + "\n";
  return s;
}

}  // namespace sdh::client
