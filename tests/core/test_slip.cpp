// SPDX-License-Identifier: Apache-2.0
// The slip detector on synthetic pad sequences at the DSACON32m's 30 frames a second: rolling
// without slip, slip along and across the pads, creep at rest, a falling force, and noise alone,
// each counted as false positives or false negatives over many seeded runs.
#include "sdh/slip.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <random>

using namespace sdh;

namespace {

constexpr double kFrame_s = 1.0 / 30.0;

/// Two pads with a contact each, as process_pad would give them.
struct Pads {
  std::array<double, 2> along_mm{20.0, 22.0};
  std::array<double, 2> across_mm{0.0, 0.0};
  double force_n = 2.2;

  std::array<Contact, 2> contacts(std::mt19937& random, double noise_mm, double force_noise_n) const {
    std::normal_distribution<double> n(0.0, 1.0);
    std::array<Contact, 2> c{};
    for (int i = 0; i < 2; ++i) {
      c[i].present = true;
      c[i].along_mm = along_mm[i] + noise_mm * n(random);
      c[i].across_mm = across_mm[i] + noise_mm * n(random);
      c[i].force_n = force_n + force_noise_n * n(random);
    }
    return c;
  }
};

// The barycenter of a contact at rest on the emulator wanders by at most 0.05 mm (standard
// deviation) from frame to frame, within 0.11 mm over 10 s; these sequences use 0.25 mm, as a
// noisier real pad might, and forces ±0.1 N.
constexpr double kNoise_mm = 0.25;
constexpr double kForceNoise_n = 0.1;

/// Runs `frames` still frames where `change(pads, k)` moves the contacts, from a fresh detector;
/// returns the first detection (or none).
template <typename Change>
SlipReport run_still(std::uint32_t seed, int frames, Change change) {
  SlipDetector detector{SlipParams{}};
  std::mt19937 random(seed);
  Pads pads;
  for (int k = 0; k < frames; ++k) {
    change(pads, k);
    const SlipReport r = detector.observe(k * kFrame_s, pads.contacts(random, kNoise_mm, kForceNoise_n));
    if (r.detected()) return r;
  }
  return {};
}

}  // namespace

TEST_CASE("slip detector: noise alone, at rest, gives no false alarm") {
  int false_positives = 0;
  constexpr int kRuns = 200;
  for (std::uint32_t seed = 1; seed <= kRuns; ++seed) {
    // 10 s held still each: 300 frames.
    if (run_still(seed, 300, [](Pads&, int) {}).detected()) ++false_positives;
  }
  INFO(false_positives << " of " << kRuns << " runs of 10 s");
  CHECK(false_positives == 0);
}

TEST_CASE("slip detector: the object sliding down both pads is a slide, with its evidence") {
  int false_negatives = 0;
  int wrong_kind = 0;
  constexpr int kRuns = 100;
  for (std::uint32_t seed = 1; seed <= kRuns; ++seed) {
    // 5 mm/s towards the joints on both pads, from the second second on.
    const SlipReport r = run_still(seed, 90, [](Pads& p, int k) {
      if (k < 30) return;
      p.along_mm[0] -= 5.0 * kFrame_s;
      p.along_mm[1] -= 5.0 * kFrame_s;
    });
    if (!r.detected()) {
      ++false_negatives;
      continue;
    }
    if (r.kind != SlipKind::slide) ++wrong_kind;
    CHECK(r.along_mm[0] < 0.0);
    CHECK(r.along_mm[1] < 0.0);
    CHECK(r.distance_mm > SlipParams{}.creep_mm);
    CHECK(r.speed_mm_s > 0.0);
  }
  CHECK(false_negatives == 0);
  // Early in a fast slide the noise can make one pad's motion look twice the other's: a creep.
  INFO(wrong_kind << " of " << kRuns << " classified otherwise");
  CHECK(wrong_kind <= kRuns / 20);
}

TEST_CASE("slip detector: contacts moving opposite ways along the pads is a tipping object") {
  int tips = 0;
  int detected = 0;
  for (std::uint32_t seed = 1; seed <= 50; ++seed) {
    const SlipReport r = run_still(seed, 90, [](Pads& p, int k) {
      if (k < 15) return;
      p.along_mm[0] += 3.0 * kFrame_s;
      p.along_mm[1] -= 3.0 * kFrame_s;
    });
    tips += r.kind == SlipKind::tip;
    detected += r.detected();
  }
  CHECK(detected == 50);
  CHECK(tips >= 48);
}

TEST_CASE("slip detector: one contact creeping across its pad is a creep on that pad") {
  int creeps_on_pad_1 = 0;
  for (std::uint32_t seed = 1; seed <= 50; ++seed) {
    const SlipReport r = run_still(seed, 120, [](Pads& p, int k) {
      if (k >= 15) p.across_mm[1] += 2.0 * kFrame_s;
    });
    creeps_on_pad_1 += r.kind == SlipKind::creep && r.pad == 1;
  }
  CHECK(creeps_on_pad_1 == 50);
}

TEST_CASE("slip detector: a slow creep is found once it has gone the threshold, not before") {
  // 0.5 mm/s: the threshold of 0.8 mm is gone after 1.6 s.
  int early = 0;
  int missed = 0;
  for (std::uint32_t seed = 1; seed <= 50; ++seed) {
    SlipDetector detector{SlipParams{}};
    std::mt19937 random(seed);
    Pads pads;
    int found_at = -1;
    for (int k = 0; k < 150 && found_at < 0; ++k) {
      pads.along_mm[0] += 0.5 * kFrame_s;
      pads.along_mm[1] += 0.5 * kFrame_s;
      if (detector.observe(k * kFrame_s, pads.contacts(random, kNoise_mm, kForceNoise_n)).detected()) found_at = k;
    }
    if (found_at < 0)
      ++missed;
    else if (found_at * kFrame_s < 0.8)
      ++early;  // under half the threshold's distance
  }
  CHECK(missed == 0);
  CHECK(early == 0);
}

TEST_CASE("slip detector: a grasp force falling by a third at rest is a force drop") {
  const SlipReport r = run_still(3, 60, [](Pads& p, int k) {
    if (k >= 10 && p.force_n > 1.2) p.force_n -= 0.1;
  });
  CHECK(r.kind == SlipKind::force_drop);
  CHECK(r.force_drop_n > 0.3 * 2.2);
}

TEST_CASE("slip detector: contacts that rolled in a step are not a slip once the watch starts afresh") {
  SlipDetector detector{SlipParams{}};
  std::mt19937 random(5);
  Pads pads;
  int alarms = 0;
  for (int step = 0; step < 100; ++step) {
    // A step: the contacts roll 1.2 mm in 0.2 s, the fingers moving; then 0.3 s still.
    // The core starts the watch afresh after each step (Core::watch_for_slip).
    pads.along_mm[0] += 1.2;
    pads.along_mm[1] -= 1.2;
    detector.reset();
    for (int k = 6; k < 15; ++k) {
      alarms +=
          detector.observe((step * 15 + k) * kFrame_s, pads.contacts(random, kNoise_mm, kForceNoise_n)).detected();
    }
    if (pads.along_mm[0] > 35.0) pads = Pads{};
  }
  CHECK(alarms == 0);
}

TEST_CASE("slip detector: a step that rolls unlike the last is a rolling slip") {
  const SlipDetector detector{SlipParams{}};
  // As the last step: no slip, within noise.
  CHECK_FALSE(detector.check_rolling({0.62, -0.55}, {0.60, -0.50}, 0.3).detected());
  // A flat side at the cone's edge: 1.5 mm off the last step's rolling, no slip.
  CHECK_FALSE(detector.check_rolling({-0.9, -0.5}, {0.60, -0.50}, 0.3).detected());
  // Both contacts ran 3 mm towards the joints beyond what rolling gave: the object slid down.
  const SlipReport r = detector.check_rolling({-2.4, -3.5}, {0.60, -0.50}, 0.3);
  CHECK(r.kind == SlipKind::rolling);
  CHECK(r.pad == 0);
  CHECK(r.distance_mm == Approx(3.0));
  CHECK(r.speed_mm_s == Approx(3.0 / 0.3));
}
