// SPDX-License-Identifier: Apache-2.0
// A pad's texel matrix (DSACON32m layout) to one contact.
#include "sdh/tactile.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <random>

using namespace sdh;
using Catch::Detail::Approx;

namespace {
const HandGeometry kHand{};
const PadLayout& kDistal = kHand.distal_pad;
const PadLayout& kProximal = kHand.proximal_pad;
const TactileCalibration kCal{};
// The default calibration, written out: a full-scale texel carries 3.6 N.
constexpr double kNewtonsPerCount = 3.6 / 4095.0;

using DistalFrame = std::array<std::uint16_t, kDistalTexels>;
void set(DistalFrame& f, int row, int col, std::uint16_t v) { f[static_cast<std::size_t>(row * 6 + col)] = v; }
}  // namespace

TEST_CASE("an empty pad has no contact", "[tactile]") {
  const DistalFrame f{};
  const Contact c = process_pad(kDistal, kCal, f);
  CHECK_FALSE(c.present);
  CHECK(c.force_n == 0.0);
  CHECK(c.invalid == 0);
}

TEST_CASE("noise-only frames give no contact", "[tactile]") {
  std::mt19937 rng(3);
  // Unloaded pads read 30-50 counts at the highest sensitivity: every texel gets that, with a
  // tail that now and then crosses the threshold on its own.
  std::normal_distribution<double> noise(30.0, 12.0);
  for (int n = 0; n < 2000; ++n) {
    DistalFrame f{};
    for (int row = 0; row < 13; ++row)
      for (int col = 0; col < 6; ++col)
        if (kDistal.has_texel(row, col))
          set(f, row, col, static_cast<std::uint16_t>(std::clamp(noise(rng), 0.0, 4095.0)));
    REQUIRE_FALSE(process_pad(kDistal, kCal, f).present);
  }
}

TEST_CASE("one texel: force, position along and across the pad", "[tactile]") {
  DistalFrame f{};
  // Row 12 is at the joint end (row 0 at the tip), column 5 is the last column.
  set(f, 12, 5, 2000);
  const Contact c = process_pad(kDistal, kCal, f);
  REQUIRE(c.present);
  CHECK(c.force_n == Approx(2000 * kNewtonsPerCount));
  CHECK(c.along_mm == Approx(1.7));   // half a 3.4 mm texel from the joint end
  CHECK(c.across_mm == Approx(8.5));  // 2.5 texels from the centre line
  CHECK(c.area_mm2 == Approx(3.4 * 3.4));
  CHECK(c.texels == 1);
  CHECK(c.saturated == 0);
}

TEST_CASE("the barycenter is the pressure-weighted mean, force the sum of p·A", "[tactile]") {
  DistalFrame f{};
  set(f, 8, 2, 1000);  // 4.5 rows from the joint end: 15.3 mm along
  set(f, 7, 2, 3000);  // 5.5 rows: 18.7 mm
  set(f, 7, 3, 1000);
  const Contact c = process_pad(kDistal, kCal, f);
  REQUIRE(c.present);
  CHECK(c.force_n == Approx(5000 * kNewtonsPerCount));
  CHECK(c.along_mm == Approx((1000 * 15.3 + 4000 * 18.7) / 5000.0));
  CHECK(c.across_mm == Approx((4000 * -1.7 + 1000 * 1.7) / 5000.0));
  CHECK(c.texels == 3);
  CHECK(c.area_mm2 == Approx(3 * 11.56));
}

TEST_CASE("texels at or below the threshold do not count", "[tactile]") {
  DistalFrame f{};
  set(f, 6, 2, 1500);
  set(f, 6, 3, 80);  // exactly the threshold: noise
  set(f, 5, 3, 81);
  const Contact c = process_pad(kDistal, kCal, f);
  CHECK(c.texels == 2);
  CHECK(c.force_n == Approx(1581 * kNewtonsPerCount));
}

TEST_CASE("a lone texel just over the threshold is not yet a contact", "[tactile]") {
  DistalFrame f{};
  set(f, 6, 2, 100);  // 0.088 N, below the 0.1 N minimum
  CHECK_FALSE(process_pad(kDistal, kCal, f).present);
  set(f, 6, 2, 120);  // 0.105 N
  CHECK(process_pad(kDistal, kCal, f).present);
}

TEST_CASE("saturated texels are counted", "[tactile]") {
  DistalFrame f{};
  set(f, 6, 2, 3500);
  set(f, 6, 3, 4095);
  set(f, 6, 4, 3499);
  CHECK(process_pad(kDistal, kCal, f).saturated == 2);
}

TEST_CASE("texels that do not exist on the narrow tip, or exceed 12 bits, are ignored and counted", "[tactile]") {
  DistalFrame f{};
  set(f, 0, 0, 900);  // rows 0-4 have only columns 1-4
  set(f, 4, 5, 900);
  set(f, 5, 5, 4096);  // not a 12-bit value
  set(f, 5, 0, 900);   // row 5 is full width: a real texel
  const Contact c = process_pad(kDistal, kCal, f);
  CHECK(c.invalid == 3);
  CHECK(c.texels == 1);
  CHECK(c.along_mm == Approx(44.2 - 5.5 * 3.4));
}

TEST_CASE("the pad's shape: 68 distal texels, 84 proximal", "[tactile]") {
  int distal = 0, proximal = 0;
  for (int r = 0; r < 14; ++r)
    for (int c = 0; c < 6; ++c) {
      distal += kDistal.has_texel(r, c);
      proximal += kProximal.has_texel(r, c);
    }
  CHECK(distal == 68);
  CHECK(proximal == 84);
}

TEST_CASE("a frame of the wrong size gives no contact and is counted", "[tactile]") {
  const std::array<std::uint16_t, 10> short_frame{1000, 1000, 1000};
  const Contact c = process_pad(kDistal, kCal, short_frame);
  CHECK_FALSE(c.present);
  CHECK(c.invalid == 10);
}

TEST_CASE("the proximal 6x14 layout", "[tactile]") {
  std::array<std::uint16_t, kProximalTexels> f{};
  f[13 * 6 + 0] = 1000;  // joint end, first column
  const Contact c = process_pad(kProximal, kCal, f);
  REQUIRE(c.present);
  CHECK(c.along_mm == Approx(1.7));
  CHECK(c.across_mm == Approx(-8.5));
}
