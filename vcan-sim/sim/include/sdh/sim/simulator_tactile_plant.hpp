// SPDX-License-Identifier: Apache-2.0
#pragma once
// The DSACON32m server's TactilePlant over the MuJoCo Simulator's synthesised frames.
//
// The timestamp is the frame's nominal time on the controller's millisecond clock: frames are
// published at a fixed rate from the simulator's start, so frame n was taken at n / rate. That
// keeps the plant stateless and the stamps free of the step size's jitter.

#include "sdh/sim/simulator.hpp"
#include "sdh/sim/tactile_plant.hpp"

namespace sdh::sim {

static_assert(kTexelCount == static_cast<std::size_t>(kFrameTexels),
              "the physics and the protocol agree on 486 texels");

class SimulatorTactilePlant final : public TactilePlant {
 public:
  /// `simulator` must outlive the plant; `frame_rate_hz` is the one its SimConfig's tactile
  /// synthesis publishes at.
  SimulatorTactilePlant(const Simulator& simulator, double frame_rate_hz);

  std::span<const std::uint16_t, kTexelCount> latest_texels() const override;
  std::uint32_t latest_timestamp_ms() const override;

 private:
  const Simulator& simulator_;
  double frame_period_ms_;
};

}  // namespace sdh::sim
