// SPDX-License-Identifier: Apache-2.0
// The pad calibration end to end, in lockstep: the emulator plays a fingertip pad whose true
// scale differs from the configured one and a known weight resting on it, the daemon's control
// tick reads it, and `sdh-teleop calibrate`'s own code (PadCalibration) takes the daemon's
// telemetry lines as the client reads them from `watch`. The scale it finds, loaded into the
// configuration, makes the daemon's pad force the true one.
#include "control_rig.hpp"
#include "pad_calibration.hpp"
#include "telemetry_record.hpp"

#include <array>
#include <string>

namespace {

using namespace daemon_test;
using Catch::Detail::Approx;

constexpr double kG = client::kStandardGravity_m_s2;

/// The emulator with SDH2 finger `finger`'s fingertip pad reading `true_gain` times what it
/// carries and `load_n` resting on it, as sdh-sim --pad-scale FINGER=GAIN --pad-load FINGER=N.
sim::SimConfig pad_on_the_bench(int finger, double true_gain, double load_n) {
  sim::SimConfig s;
  const int planar = finger == 0 ? 0 : 1;
  s.tactile.gain[finger * 2 + 1] = true_gain;  // the distal matrix of SDH2 finger 0 or 2
  s.pad_load_n[planar] = load_n;
  return s;
}

DaemonConfig with_pad_scale(const std::array<double, 2>& pad_scale) {
  DaemonConfig c;
  c.pad_scale = pad_scale;
  return c;
}

/// The daemon up on the emulated hand, nothing grasped, and then `calibrate` fed every tick's
/// telemetry as a `watch` line, until it has its seconds.
client::PadCalibrationResult calibrate(lockstep::LockstepRig& rig, const client::PadCalibrationRequest& request) {
  REQUIRE(rig.run_until(20.0, [&] { return rig.control->ready(); }));
  rig.run_for(0.5);  // the weight has settled on the pad, as an operator waits before running it
  client::PadCalibration calibration(request);
  bool more = true;
  while (more) {
    REQUIRE(rig.now_s < 60.0);
    const std::uint64_t tick = rig.telemetry().tick;
    rig.run_until(1.0, [&] { return rig.telemetry().tick != tick; });
    std::array<char, kMaxJsonBytes> line{};
    const std::size_t n = write_json_line(rig.telemetry(), line);
    REQUIRE(n > 0);
    const client::TelemetryParse parsed = client::parse_telemetry_line(std::string_view(line.data(), n - 1));
    INFO(parsed.error);
    REQUIRE(parsed.record);
    more = calibration.add(*parsed.record);
  }
  return calibration.result();
}

/// The daemon's mean force on a pad over a second, its configured scale applied.
double daemon_pad_force_n(lockstep::LockstepRig& rig, int finger) {
  double sum = 0.0;
  int n = 0;
  for (int i = 0; i < 100; ++i) {
    rig.run_for(0.01);
    sum += rig.telemetry().pad_force_n[finger == 0 ? 0 : 1];
    ++n;
  }
  return sum / n;
}

}  // namespace

TEST_CASE("pad calibration: a pad reading 0.7 of its load is given back its true scale within 5% by a 200 g weight") {
  for (const int finger : {0, 2}) {
    CAPTURE(finger);
    const double true_gain = 0.7;
    const double load_n = 0.200 * kG;
    lockstep::LockstepRig rig(scenario("wood_block"), DaemonConfig{}, sim::Sdh2ServerConfig{},
                              pad_on_the_bench(finger, true_gain, load_n));
    const client::PadCalibrationResult r = calibrate(rig, {.finger = finger, .mass_g = 200.0, .seconds = 5.0});
    INFO(r.error);
    REQUIRE(r.ok());
    CHECK(r.readings >= 500);
    CHECK(r.span_s == Approx(5.0).margin(0.02));
    CHECK(r.expected_n == Approx(load_n));
    CHECK(r.old_scale == 1.0);
    // The nominal calibration reads the pad 30% low; the scale that makes it read true is 1/0.7.
    CHECK(r.mean_n == Approx(true_gain * load_n).epsilon(0.05));
    CHECK(r.scale == Approx(1.0 / true_gain).epsilon(0.05));
    CHECK(r.spread < 0.01);
    // The other pad keeps its scale in the line to write.
    CHECK(r.pad_scale[finger == 0 ? 1 : 0] == 1.0);
    CHECK(r.pad_scale[finger == 0 ? 0 : 1] == r.scale);
    // Nothing moved the hand meanwhile.
    CHECK(rig.sdh2_server.counters().motion_requests() == 0);
  }
}

TEST_CASE("pad calibration: with the scale found loaded, the daemon reads the pad's true force within 5%") {
  const double true_gain = 0.7;
  std::array<double, 2> pad_scale{1.0, 1.0};
  {
    lockstep::LockstepRig rig(scenario("wood_block"), DaemonConfig{}, sim::Sdh2ServerConfig{},
                              pad_on_the_bench(0, true_gain, 0.200 * kG));
    const client::PadCalibrationResult r = calibrate(rig, {.finger = 0, .mass_g = 200.0, .seconds = 3.0});
    INFO(r.error);
    REQUIRE(r.ok());
    pad_scale = r.pad_scale;
    // The line the operator pastes, as the configuration parser reads it back.
    const std::string line = client::pad_scale_line(pad_scale);
    const ConfigResult parsed =
        parse_config("[tactile]\n" + line + "\n[links.tactile]\ndevice = \"/dev/ttyUSB0\"\n", "calibrated.toml");
    INFO(line << " -> " << parsed.error);
    REQUIRE(parsed.config);
    CHECK(parsed.config->pad_scale[0] == Approx(pad_scale[0]).margin(0.0005));
    CHECK(parsed.config->pad_scale[1] == 1.0);
  }
  // The daemon restarted with it: another weight, 300 g, read true; the uncalibrated pad beside
  // it reads 30% low.
  for (const double grams : {300.0, 150.0}) {
    CAPTURE(grams);
    const double load_n = grams * 1e-3 * kG;
    lockstep::LockstepRig calibrated(scenario("wood_block"), with_pad_scale(pad_scale), sim::Sdh2ServerConfig{},
                                     pad_on_the_bench(0, true_gain, load_n));
    REQUIRE(calibrated.run_until(20.0, [&] { return calibrated.control->ready(); }));
    calibrated.run_for(0.5);
    CHECK(calibrated.telemetry().pad_scale == pad_scale);
    const double truth_n = calibrated.simulator.truth().pads[1].normal_force_n;
    CHECK(truth_n == Approx(load_n));
    CHECK(daemon_pad_force_n(calibrated, 0) == Approx(truth_n).epsilon(0.05));

    lockstep::LockstepRig uncalibrated(scenario("wood_block"), DaemonConfig{}, sim::Sdh2ServerConfig{},
                                       pad_on_the_bench(0, true_gain, load_n));
    REQUIRE(uncalibrated.run_until(20.0, [&] { return uncalibrated.control->ready(); }));
    uncalibrated.run_for(0.5);
    CHECK(daemon_pad_force_n(uncalibrated, 0) < 0.75 * truth_n);
  }
}

TEST_CASE("pad calibration: no weight on the pad, or a grasp, gives no scale") {
  {
    lockstep::LockstepRig rig(scenario("wood_block"), DaemonConfig{}, sim::Sdh2ServerConfig{},
                              pad_on_the_bench(2, 0.7, 0.200 * kG));  // the weight on the other pad
    const client::PadCalibrationResult r = calibrate(rig, {.finger = 0, .mass_g = 200.0, .seconds = 1.0});
    CHECK_FALSE(r.ok());
    CHECK_THAT(r.error, Catch::Matchers::StartsWith("finger 0's pad felt nothing in"));
  }
  {
    ControlRig rig("wood_block");
    REQUIRE(rig.run_until(20.0, [&] { return rig.control->ready(); }));
    REQUIRE(rig.request(Verb::close).ok);
    REQUIRE(rig.run_until(10.0, [&] { return rig.telemetry().grasp_established; }));
    client::PadCalibration calibration({.finger = 0, .mass_g = 200.0, .seconds = 1.0});
    std::array<char, kMaxJsonBytes> line{};
    const std::size_t n = write_json_line(rig.telemetry(), line);
    const client::TelemetryParse parsed = client::parse_telemetry_line(std::string_view(line.data(), n - 1));
    REQUIRE(parsed.record);
    CHECK_FALSE(calibration.add(*parsed.record));
    CHECK_THAT(calibration.result().error, Catch::Matchers::StartsWith("the hand is in state grasp: open it"));
  }
}
