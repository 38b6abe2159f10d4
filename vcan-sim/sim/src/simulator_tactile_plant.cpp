// SPDX-License-Identifier: Apache-2.0
#include "sdh/sim/simulator_tactile_plant.hpp"

#include <cmath>

namespace sdh::sim {

SimulatorTactilePlant::SimulatorTactilePlant(const Simulator& simulator, double frame_rate_hz)
    : simulator_(simulator), frame_period_ms_(1000.0 / frame_rate_hz) {}

std::span<const std::uint16_t, kTexelCount> SimulatorTactilePlant::latest_texels() const {
  return std::span<const std::uint16_t, kTexelCount>(simulator_.tactile_frame());
}

std::uint32_t SimulatorTactilePlant::latest_timestamp_ms() const {
  // The controller's clock wraps at 2^32 ms; fmod keeps the conversion defined past that.
  const double stamp_ms = std::fmod(std::round(simulator_.tactile_frames() * frame_period_ms_), 4294967296.0);
  return static_cast<std::uint32_t>(stamp_ms);
}

}  // namespace sdh::sim
