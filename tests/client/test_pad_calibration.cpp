// SPDX-License-Identifier: Apache-2.0
// `sdh-teleop calibrate`'s judgement of the readings: the scale from a steady reading, and no
// scale, with the reason, from readings that cannot give one.
#include "pad_calibration.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace sdh::client;
using Catch::Detail::Approx;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

/// The daemon at rest, nothing grasped, finger 0's pad reading `force_n` with `scale`.
TelemetryRecord at_rest(double time_s, double force_n, std::array<double, 2> scale = {1.0, 1.0}) {
  TelemetryRecord r;
  r.time_s = time_s;
  r.state = "init";
  r.grasped = false;
  r.pad_force_n = {{force_n, 0.0}};
  r.pad_scale = scale;
  r.pad_saturated = {{0.0, 0.0}};
  r.faults = std::vector<std::string>{};
  r.tactile_link = "up";
  return r;
}

/// Feeds ticks 10 ms apart, force from `force_at(i)`, until the calibration has enough.
template <class F>
PadCalibrationResult run(PadCalibration& c, F force_at, std::array<double, 2> scale = {1.0, 1.0}) {
  for (int i = 0; i < 10'000 && c.add(at_rest(100.0 + 0.01 * i, force_at(i), scale)); ++i) {
  }
  return c.result();
}

}  // namespace

TEST_CASE("calibrate: a steady reading gives m·g over what the pad itself read", "[calibration]") {
  PadCalibration c({.finger = 0, .mass_g = 200.0, .seconds = 5.0});
  const PadCalibrationResult r = run(c, [](int i) { return i % 2 ? 1.38 : 1.36; });
  INFO(r.error);
  REQUIRE(r.ok());
  CHECK(c.done());
  CHECK(r.readings == 501);
  CHECK(r.span_s == Approx(5.0));
  CHECK(r.expected_n == Approx(1.96133));
  CHECK(r.mean_n == Approx(1.37).epsilon(1e-3));
  CHECK(r.spread == Approx(0.0073).epsilon(0.02));
  CHECK(r.scale == Approx(1.96133 / 1.37).epsilon(1e-3));
  CHECK(r.pad_scale[0] == r.scale);
  CHECK(r.pad_scale[1] == 1.0);
  CHECK(pad_scale_line(r.pad_scale) == "pad_scale = [1.432, 1.000]");
  const std::string text = describe({.finger = 0, .mass_g = 200.0, .seconds = 5.0}, r);
  CHECK_THAT(text, StartsWith("finger 0's pad: 1.370 N over 5.0 s (501 readings, spread 0.7%) read with scale "
                              "1.000; 200.0 g weighs 1.961 N\nscale 1.432 (was 1.000)\n"));
  CHECK_THAT(text, Contains("under [tactile]"));
  CHECK_THAT(text, Contains("\npad_scale = [1.432, 1.000]\n"));
}

TEST_CASE("calibrate: a pad read with a scale already is measured by what it read without it", "[calibration]") {
  // Finger 2's pad, read with 1.25 (and finger 0's with 0.9, kept): it read 2.5 N, so 2.0 N of its own.
  PadCalibration c({.finger = 2, .mass_g = 300.0, .seconds = 1.0});
  PadCalibrationResult r;
  for (int i = 0; c.add([&] {
         TelemetryRecord t = at_rest(0.01 * i, 0.0, {0.9, 1.25});
         t.pad_force_n = {{0.0, 2.5}};
         return t;
       }());
       ++i) {
  }
  r = c.result();
  INFO(r.error);
  REQUIRE(r.ok());
  CHECK(r.old_scale == 1.25);
  CHECK(r.scale == Approx(0.3 * kStandardGravity_m_s2 / 2.0));
  CHECK(pad_scale_line(r.pad_scale) == "pad_scale = [0.900, 1.471]");
}

TEST_CASE("calibrate: readings that cannot give a scale say why", "[calibration]") {
  const PadCalibrationRequest request{.finger = 0, .mass_g = 200.0, .seconds = 1.0};
  {
    PadCalibration c(request);
    CHECK_THAT(run(c, [](int i) { return i == 50 ? 0.0 : 1.4; }).error,
               StartsWith("finger 0's pad felt nothing in 1 of 101 readings: is the weight on it"));
  }
  {
    PadCalibration c(request);
    CHECK_THAT(run(c, [](int i) { return i < 50 ? 1.2 : 1.6; }).error,
               StartsWith("finger 0's pad's reading varied by 14.3% (more than 3%): the weight or the hand moved"));
  }
  {
    PadCalibration c(request);
    TelemetryRecord saturated = at_rest(0.0, 3.0);
    saturated.pad_saturated = {{2.0, 0.0}};
    c.add(saturated);
    CHECK_THAT(run(c, [](int) { return 3.0; }).error,
               StartsWith("finger 0's pad had 2 saturated texel(s): it reads low"));
  }
  {
    PadCalibration c(request);  // 200 g read as 0.3 N: a scale of 6.5
    CHECK_THAT(run(c, [](int) { return 0.3; }).error,
               StartsWith("the scale would be 6.538, outside the 0.25-4 the configuration accepts"));
  }
  {
    PadCalibration c(request);
    c.add(at_rest(0.0, 1.4));
    CHECK_FALSE(c.done());
    CHECK(c.result().error == "not enough readings: 1 over 0.00 s of the 1.0 s asked for");
  }
}

TEST_CASE("calibrate: a hand that holds something, a tactile link not up or an older daemon end it at once",
          "[calibration]") {
  const PadCalibrationRequest request{.finger = 0, .mass_g = 200.0, .seconds = 1.0};
  {
    PadCalibration c(request);
    TelemetryRecord r = at_rest(0.0, 1.4);
    r.state = "grasp";
    r.grasped = true;
    CHECK_FALSE(c.add(r));
    CHECK(c.done());
    CHECK_THAT(c.result().error, StartsWith("the hand is in state grasp: open it (`sdh-teleop open`)"));
  }
  {
    PadCalibration c(request);
    TelemetryRecord r = at_rest(0.0, 1.4);
    r.state = "close";
    CHECK_FALSE(c.add(r));
    CHECK_THAT(c.result().error, StartsWith("the hand is in state close"));
  }
  {
    PadCalibration c(request);
    TelemetryRecord r = at_rest(0.0, 1.4);
    r.tactile_link = "bringup";
    CHECK_FALSE(c.add(r));
    CHECK_THAT(c.result().error, StartsWith("the tactile link is bringup, not up"));
  }
  {
    PadCalibration c(request);
    TelemetryRecord r = at_rest(0.0, 1.4);
    r.faults = std::vector<std::string>{"tactile_stale"};
    CHECK_FALSE(c.add(r));
    CHECK_THAT(c.result().error, StartsWith("tactile_stale is latched"));
  }
  {
    PadCalibration c(request);
    TelemetryRecord r = at_rest(0.0, 1.4);
    r.pad_scale.reset();
    CHECK_FALSE(c.add(r));
    CHECK_THAT(c.result().error, StartsWith("the daemon's telemetry has no pad_scale: it is older than this client"));
  }
}
