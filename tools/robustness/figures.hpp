// SPDX-License-Identifier: Apache-2.0
#pragma once
// The robustness figures from a set of episodes: falls with their 95% upper bound, the
// orientation estimate's error, refusals by reason and the rotation reached per object family.

#include "episode.hpp"

#include "sdh/acceptance.hpp"

#include <array>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace sdh::robustness {

/// One-sided 95% Clopper–Pearson upper bound on a rate seen `events` times in `trials`: the p at
/// which seeing at most `events` has probability 0.05 (1 − 0.05^(1/n) for none).
double upper_bound_95(int events, int trials);

/// The nearest-rank percentile (0–100) of `values`, which it sorts; 0 when empty.
double percentile(std::vector<double>& values, double percent);

/// The estimate's error the experiments hold to (the texel pitch bounds what is achievable).
constexpr double kEstimateBoundDeg = acceptance::kMaxEstimateErrorDeg;
/// What the estimate resolves without any slip (its error over a whole session on the shipped
/// objects stays within a few tenths of a degree).
constexpr double kEstimateResolutionDeg = 0.25;

struct FamilyFigures {
  int episodes = 0;
  int falls = 0;
  std::vector<double> ccw_reached_deg;  ///< per grasped episode, the most counter-clockwise
  std::vector<double> cw_reached_deg;   ///< and the most clockwise true rotation
};

/// A press slipped when its true and estimated rotations differ by more than this (and the
/// finer count's threshold beside it).
constexpr double kSlipDeg = 1.0;
constexpr double kFineSlipDeg = 0.5;
/// A press slid when the object slid this far along a distal pad by the truth's slip speed, and
/// stood still under kStillMm (the emulator's soft contacts creep a little while they roll).
constexpr double kSlidMm = 1.0;
constexpr double kStillMm = 0.25;

/// SlipKind's codes, none included.
constexpr int kSlipKinds = static_cast<int>(SlipKind::rolling) + 1;

/// Mass and μ_true bands of the breakdown: [lower edge, next band's lower edge).
constexpr std::array<double, 4> kMassBandsG{15.0, 60.0, 150.0, 300.0};
constexpr std::array<double, 4> kMuBands{0.40, 0.50, 0.60, 0.90};
constexpr int kBands = 3;

/// One row of the breakdown by family, mass band or μ_true band.
struct Row {
  int episodes = 0;
  int grasped = 0;
  int falls = 0;            ///< fell while turning (Ending::fell)
  int fell_at_release = 0;  ///< fell when the hand-over let go, before any press
  int dropped_closing = 0;
  int not_grasped = 0;
  int not_carried = 0;   ///< grasped, never carried: the hand-over kept the object
  int beyond_bound = 0;  ///< grasped episodes whose estimate left kEstimateBoundDeg
  std::vector<double> error_deg;
  int presses_judged = 0;        ///< presses while grasped
  int slipped_presses = 0;       ///< by more than kSlipDeg
  int fine_slipped_presses = 0;  ///< by more than kFineSlipDeg
  int slipped_episodes = 0;      ///< with a press slipped by more than kSlipDeg
  int fine_slipped_episodes = 0;
  /// The slip detector judged by the truth: presses that slipped (by kSlipDeg of rotation, or
  /// kSlidMm along a pad), those of them during which the core saw a slip, and its false alarms:
  /// slips seen in presses where nothing slipped (under kFineSlipDeg and kStillMm).
  int slips_to_find = 0;
  int slips_found = 0;
  int false_alarms = 0;
  /// The same two counts by how the slip showed (SlipKind; a press may show several kinds).
  std::array<int, kSlipKinds> found_by_kind{};
  std::array<int, kSlipKinds> false_alarms_by_kind{};
  /// Whether the estimate's reported uncertainty tells the truth: presses after which the error
  /// exceeded the uncertainty (by more than kEstimateResolutionDeg), and after which it was
  /// kEstimateBoundDeg or more while the core still called the estimate trusted; and after how
  /// many it called it trusted at all (an uncertainty honest only by being always huge is useless).
  int error_beyond_uncertainty = 0;
  int trusted_beyond_bound = 0;
  int trusted_presses = 0;

  void add(const EpisodeResult& result);
};

struct Figures {
  std::array<Row, kObjectFamilies> by_family{};
  std::array<Row, kBands> by_mass{};
  std::array<Row, kBands> by_mu{};
  Row all;

  int episodes = 0;
  int grasped = 0;  ///< episodes that reached a grasp: the trials of the fall rate
  int falls = 0;
  int not_grasped = 0;
  int dropped_closing = 0;
  int not_carried = 0;
  int fell_at_release = 0;
  int stuck = 0;
  int presses = 0;
  int turns_executed = 0;
  std::vector<double> error_deg;
  std::vector<double> max_pad_force_n;  ///< per held episode (EpisodeResult::max_pad_force_n)
  std::vector<double> max_pad_peak_n;   ///< per held episode (EpisodeResult::max_pad_peak_n)
  /// Grasped episodes whose estimate was off by kEstimateBoundDeg or more after some press.
  int episodes_beyond_bound = 0;
  /// The episode with the largest estimate error, to be looked at again (--first, --verbose).
  double worst_error_deg = 0.0;
  int worst_error_episode = -1;
  int worst_error_press = 0;  ///< counted from 1 over the presses while grasped
  std::string worst_error_plan;
  std::array<long, 16> refusals{};
  std::array<FamilyFigures, kObjectFamilies> families{};
  double simulated_s = 0.0;

  void add(const EpisodePlan& plan, const EpisodeResult& result);
};

/// The summary as the README shows it; `wall_s` and `jobs` give the rate.
void print(std::FILE* out, const char* title, Figures figures, double wall_s, int jobs);

}  // namespace sdh::robustness
