// SPDX-License-Identifier: Apache-2.0
#pragma once
// One tick's telemetry as the real-time thread publishes it (a trivially copyable record for an
// SPSC queue), and its JSON line for `watch` clients and recordings, written by a non-real-time
// thread.

#include "faults.hpp"
#include "link_phase.hpp"
#include "pace.hpp"

#include "sdh/codes.hpp"
#include "sdh/core.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

namespace sdh::daemon {

struct Telemetry {
  std::uint64_t tick = 0;
  double time_s = 0.0;  ///< monotonic, since the daemon started
  State state = State::init;
  Command command = Command::none;
  Refusal refusal = Refusal::none;
  Event event = Event::none;
  bool grasp_established = false;
  double orientation_deg = 0.0;
  double contact_segment_deg = 0.0;  ///< the paper's φ: the contact segment's turn, for comparison
  std::array<double, kFingers> pad_force_n{};
  /// The force scale each pad's force was read with (the configuration's tactile.pad_scale), so
  /// that a calibration, or a recording, can tell what the pad itself read.
  std::array<double, kFingers> pad_scale{1.0, 1.0};
  /// Each pad's contacted texels at or above the saturation value: its force reads low.
  std::array<int, kFingers> pad_saturated{};
  double grasp_force_n = 0.0;
  bool force_signal = false;     ///< S_F
  bool friction_signal = false;  ///< S_G of the current configuration
  /// S_G of the turn computed this tick, which decided whether it ran; empty on other ticks.
  std::optional<bool> turn_friction_signal;
  std::array<double, 4> joints_deg{};   ///< axes 1, 2, 5, 6 as measured
  std::array<double, 4> targets_deg{};  ///< axes 1, 2, 5, 6 as commanded
  double squeeze_mm = 0.0;
  std::array<double, kFingers> contact_along_mm{};  ///< each pad's contact from its joint end; 0 without
  SlipReport slip{};                                ///< a slip seen this tick, with its evidence (kind none otherwise)
  double grip_raise_n = 0.0;                        ///< how far the force band has risen for this grasp, by slips
  std::array<double, 2> force_band_n{};             ///< the band the grip is held in, [F_min, F_max]
  double orientation_uncertainty_deg = 0.0;
  bool orientation_trusted = true;
  int queued_steps = 0;  ///< turn steps waiting for the core
  FaultSet faults{};     ///< latched
  LinkPhase joint_link = LinkPhase::down;
  LinkPhase tactile_link = LinkPhase::down;
  AxesState axes = AxesState::off;  ///< whether the hand's axes are powered and opposed
  /// The close or open taken with the axes off, which runs once they are ready; none otherwise.
  Command after_axes = Command::none;
  int joint_link_errno = 0;  ///< the transport's last failure (0: none), for the journal
  int tactile_link_errno = 0;
  double joints_age_s = 0.0;   ///< age of the joint reading; infinite before the first
  double tactile_age_s = 0.0;  ///< age of the tactile frame; infinite before the first
  /// Requests the joint link's hand answered per second, over the latest loop report's interval.
  double joint_exchanges_per_s = 0.0;
  StepPace pace{};  ///< the latest turn step's way through its stages (pace.hpp)
};

/// Fills a record from the core's inputs and outputs of one tick.
Telemetry make_telemetry(std::uint64_t tick, const Inputs& in, const Outputs& out, int queued_steps);

/// Writes `t` as one JSON object and a newline into `out`; returns the bytes written, or 0 when
/// `out` is too small (kMaxJsonBytes always suffices). Allocation-free.
std::size_t write_json_line(const Telemetry& t, std::span<char> out);
constexpr std::size_t kMaxJsonBytes = 2048;

}  // namespace sdh::daemon
