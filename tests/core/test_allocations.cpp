// SPDX-License-Identifier: Apache-2.0
// The core never touches the heap once running: counted over a long session of every path.
#include "allocation_counter.hpp"
#include "quasi_static_plant.hpp"
#include "texel_synthesis.hpp"

#include "sdh/core.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Core>

#include <array>
#include <memory>
#include <vector>

using namespace sdh;
using namespace sdh::test;

TEST_CASE("12,000 steps through close, turns, regulation and open allocate nothing", "[allocations]") {
  const CoreConfig config{};
  Core core(config);
  SlabObject object;
  object.face_tilt_rad = {deg_to_rad(3.0), deg_to_rad(-2.0)};
  QuasiStaticPlant plant(config.hand, object, {config.params.open_pose, config.params.open_pose});
  std::array<std::array<std::uint16_t, kDistalTexels>, kFingers> pads{};
  std::mt19937 rng(1);

  Inputs in;
  const auto tick = [&](int k) {
    in.time_s = k * 0.01;
    in.joints = plant.joints();
    const auto truth = plant.contacts();
    for (int i = 0; i < kFingers; ++i) {
      // The raw path: texels rendered from the plant's contact, then reduced again.
      synthesize_pad(config.hand.distal_pad, config.tactile,
                     ContactBlob{.along_mm = truth[i].along_mm, .force_n = truth[i].present ? truth[i].force_n : 0.0},
                     pads[i], &rng, 8.0);
      in.contacts[i] = process_pad(config.hand.distal_pad, config.tactile, pads[i]);
    }
    // The operator: close, then alternate bursts of turns; open near the end, close again.
    const int phase = k % 2500;
    if (phase == 0) plant = QuasiStaticPlant(config.hand, object, {config.params.open_pose, config.params.open_pose});
    in.command = phase == 10                       ? Command::close
                 : phase == 2400                   ? Command::open
                 : (phase > 300 && phase % 7 == 0) ? ((phase / 400) % 2 ? Command::turn_cw : Command::turn_ccw)
                                                   : Command::none;
    const Outputs out = core.step(in);
    if (out.targets_changed) plant.command(out.targets);
    return out;
  };

  int k = 0;
  for (; k < 200; ++k) tick(k);  // warm-up: first use of everything

  std::array<int, 16> events{};
  Eigen::internal::set_is_malloc_allowed(false);
  start_counting_allocations();
  for (const int end = k + 12000; k < end; ++k) ++events[static_cast<int>(tick(k).event)];
  const std::size_t allocations = stop_counting_allocations();
  Eigen::internal::set_is_malloc_allowed(true);

  CHECK(allocations == 0);
  // The run did go through the paths it claims to cover.
  CHECK(events[static_cast<int>(Event::grasped)] >= 3);
  CHECK(events[static_cast<int>(Event::turn_started)] >= 100);
  CHECK(events[static_cast<int>(Event::move_done)] >= 100);
  CHECK(events[static_cast<int>(Event::opened)] >= 3);
}
