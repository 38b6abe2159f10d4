// SPDX-License-Identifier: Apache-2.0
// TactileFrameGate on made-up frames: a stream in order, a frame sent again, one out of order, one
// with a texel no pad can measure, the controller's clock wrapping and starting again.
#include "tactile_frame_gate.hpp"

#include <catch2/catch.hpp>

using namespace sdh;
using namespace sdh::daemon;
using Verdict = TactileFrameGate::Verdict;

namespace {

constexpr std::size_t kTexels = dsacon::kMaxTexels;  // the SDH2's six matrices

dsacon::TactileFrame frame_at(std::uint32_t timestamp_ms, std::uint16_t texel_value = 100) {
  dsacon::TactileFrame frame;
  frame.timestamp_ms = timestamp_ms;
  frame.texels.fill(0);
  for (std::size_t i = 0; i < kTexels; i += 7) frame.texels[i] = texel_value;
  return frame;
}

}  // namespace

TEST_CASE("frames in order are believed, and the same acquisition again is skipped, not held against the link") {
  TactileFrameGate gate;
  CHECK(gate.take(frame_at(1000), kTexels, 0.0) == Verdict::believed);
  CHECK(gate.take(frame_at(1033), kTexels, 0.033) == Verdict::believed);
  CHECK(gate.take(frame_at(1033), kTexels, 0.040) == Verdict::repeated);
  CHECK(gate.take(frame_at(1067), kTexels, 0.067) == Verdict::believed);
  CHECK(gate.repeated() == 1);
  CHECK(gate.rejected() == 0);
  CHECK_FALSE(gate.last_rejection());
}

TEST_CASE("a frame stamped before the last believed one is rejected with its evidence") {
  TactileFrameGate gate;
  REQUIRE(gate.take(frame_at(5000), kTexels, 1.0) == Verdict::believed);
  CHECK(gate.take(frame_at(4967), kTexels, 1.033) == Verdict::rejected);
  REQUIRE(gate.last_rejection());
  CHECK(gate.last_rejection()->kind == RejectedFrame::Kind::backwards);
  CHECK(gate.last_rejection()->timestamp_ms == 4967);
  CHECK(gate.last_rejection()->previous_timestamp_ms == 5000);
  CHECK(gate.last_rejection()->at_s == 1.033);
  // The next frame in order is believed: it is compared with the last believed, not the rejected.
  CHECK(gate.take(frame_at(5033), kTexels, 1.066) == Verdict::believed);
  CHECK(gate.rejected() == 1);
}

TEST_CASE("a texel above the 12 bits of the converter rejects the frame, and one past the layout does not count") {
  TactileFrameGate gate;
  dsacon::TactileFrame bad = frame_at(100);
  bad.texels[42] = 4096;
  CHECK(gate.take(bad, kTexels, 0.0) == Verdict::rejected);
  REQUIRE(gate.last_rejection());
  CHECK(gate.last_rejection()->kind == RejectedFrame::Kind::texel_out_of_range);
  CHECK(gate.last_rejection()->texel == 42);
  CHECK(gate.last_rejection()->value == 4096);
  // The highest value a pad measures is believed, and so is a frame whose only high texel lies
  // beyond its layout's (the frame's buffer holds the largest layout's).
  CHECK(gate.take(frame_at(133, 4095), kTexels, 0.033) == Verdict::believed);
  dsacon::TactileFrame beyond = frame_at(166);
  beyond.texels[300] = 0xFFFF;
  CHECK(gate.take(beyond, 300, 0.066) == Verdict::believed);
}

TEST_CASE("the controller's clock wrapping past 2^32 ms is in order, and after a restart any timestamp is") {
  TactileFrameGate gate;
  REQUIRE(gate.take(frame_at(0xFFFFFFF0u), kTexels, 0.0) == Verdict::believed);
  CHECK(gate.take(frame_at(0x00000011u), kTexels, 0.033) == Verdict::believed);
  CHECK(gate.take(frame_at(0xFFFFFFF0u), kTexels, 0.066) == Verdict::rejected);
  // A controller brought up again starts its clock again.
  gate.restart();
  CHECK(gate.take(frame_at(10), kTexels, 10.0) == Verdict::believed);
}

TEST_CASE("more than half of the last 32 frames rejected is what latches tactile_frames_implausible") {
  TactileFrameGate gate;
  std::uint32_t stamp_ms = 1000;
  const auto good = [&] { return gate.take(frame_at(stamp_ms += 33), kTexels, 0.0); };
  const auto bad = [&] { return gate.take(frame_at(stamp_ms += 33, 5000), kTexels, 0.0); };
  // Not judged until a window's worth has come.
  for (int i = 0; i < 20; ++i) REQUIRE(bad() == Verdict::rejected);
  CHECK(gate.rejected_in_window() == 0);
  for (int i = 0; i < 12; ++i) REQUIRE(good() == Verdict::believed);
  CHECK(gate.rejected_in_window() == 20);
  CHECK(2 * gate.rejected_in_window() > kTactileRejectionWindow);
  // Repeats are no frames judged: they neither fill nor empty the window.
  const int before = gate.rejected_in_window();
  for (int i = 0; i < 40; ++i) REQUIRE(gate.take(frame_at(stamp_ms), kTexels, 0.0) == Verdict::repeated);
  CHECK(gate.rejected_in_window() == before);
  // Good frames push the rejected ones out.
  for (int i = 0; i < 32; ++i) good();
  CHECK(gate.rejected_in_window() == 0);
}
