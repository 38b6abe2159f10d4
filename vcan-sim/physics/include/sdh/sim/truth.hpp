// SPDX-License-Identifier: Apache-2.0
#pragma once
// What really happens in the emulator, for tests and logs; never sent to the daemon.

#include <array>
#include <string>

namespace sdh::sim {

/// One pad of the two opposed fingers; index planar finger·2 + part (0 proximal, 1 distal).
/// A known weight on a fingertip pad (SimConfig::pad_load_n) counts in contact, normal_force_n
/// and along_mm; the point, the tangential force and the slip are the object's contacts' alone.
struct PadTruth {
  bool contact = false;
  double normal_force_n = 0.0;      ///< sum over the pad's contacts
  double tangential_force_n = 0.0;  ///< magnitude of the summed in-plane friction force
  double point_x_mm = 0.0;          ///< normal-force-weighted contact point, Σ_O
  double point_z_mm = 0.0;
  double along_mm = 0.0;   ///< the same point along the pad from its joint end
  double slip_mm_s = 0.0;  ///< tangential speed of the object against the pad there
  /// normal_force_n averaged over the last kSustainedForceS (first order): what the pad bears,
  /// without the one-step peaks of the solver (a finger meeting the hand-over fixture, which
  /// puts the object back each step, reads 10–30 N for 1 ms and 4 N around it).
  double sustained_force_n = 0.0;
};

constexpr double kSustainedForceS = 0.010;

constexpr int kTruthPads = 4;

struct GroundTruth {
  double time_s = 0.0;
  double object_x_mm = 0.0;
  double object_z_mm = 0.0;
  double object_angle_rad = 0.0;  ///< counter-clockwise, as φ
  std::array<PadTruth, kTruthPads> pads{};
  bool released = false;  ///< the hand-over fixture has let go (both fingers gripped it; SimConfig)
  bool dropped = false;   ///< latched: the object left the fingers
  double dropped_at_s = -1.0;
};

/// One JSON object on one line, keys in a fixed order, numbers with fixed precision.
std::string truth_json_line(const GroundTruth& truth);

}  // namespace sdh::sim
