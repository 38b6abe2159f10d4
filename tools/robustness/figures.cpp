// SPDX-License-Identifier: Apache-2.0
#include "figures.hpp"

#include "sdh/codes.hpp"
#include "sdh/params.hpp"

#include <algorithm>
#include <cmath>

namespace sdh::robustness {
namespace {

/// P(X ≤ k) for X ~ Binomial(n, p), summed in logs so that n in the thousands stays finite.
double binomial_cdf(int k, int n, double p) {
  if (p <= 0.0) return 1.0;
  if (p >= 1.0) return k >= n ? 1.0 : 0.0;
  double sum = 0.0;
  for (int i = 0; i <= k; ++i) {
    const double log_term = std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) + i * std::log(p) +
                            (n - i) * std::log1p(-p);
    sum += std::exp(log_term);
  }
  return sum;
}

}  // namespace

double upper_bound_95(int events, int trials) {
  if (trials <= 0 || events >= trials) return 1.0;
  // The CDF falls monotonically in p; bisect for where it crosses 0.05.
  double lo = static_cast<double>(events) / trials;
  double hi = 1.0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (binomial_cdf(events, trials, mid) > 0.05 ? lo : hi) = mid;
  }
  return hi;
}

double percentile(std::vector<double>& values, double percent) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double rank = std::ceil(percent / 100.0 * static_cast<double>(values.size()));
  const std::size_t index = static_cast<std::size_t>(std::clamp(rank, 1.0, static_cast<double>(values.size()))) - 1;
  return values[index];
}

namespace {

/// The band of `value` among `edges` (the last band includes its upper edge); -1 outside.
int band_of(const std::array<double, 4>& edges, double value) {
  for (int b = 0; b < kBands; ++b) {
    const bool last = b == kBands - 1;
    if (value >= edges[static_cast<std::size_t>(b)] - 1e-9 &&
        (value < edges[static_cast<std::size_t>(b) + 1] ||
         (last && value <= edges[static_cast<std::size_t>(b) + 1] + 1e-9))) {
      return b;
    }
  }
  return -1;
}

}  // namespace

void Row::add(const EpisodeResult& result) {
  ++episodes;
  switch (result.ending) {
    case Ending::not_grasped: ++not_grasped; return;
    case Ending::dropped_closing: ++dropped_closing; return;
    case Ending::not_carried: ++not_carried; return;
    case Ending::fell: ++falls; break;
    case Ending::fell_at_release: ++fell_at_release; break;
    case Ending::completed:
    case Ending::stuck: break;
  }
  ++grasped;
  error_deg.insert(error_deg.end(), result.error_deg.begin(), result.error_deg.end());
  const auto worst = std::max_element(result.error_deg.begin(), result.error_deg.end());
  if (worst != result.error_deg.end() && *worst >= kEstimateBoundDeg) ++beyond_bound;
  bool slipped = false;
  bool fine_slipped = false;
  for (const PressRecord& p : result.press_records) {
    ++presses_judged;
    if (p.slip_deg() > kFineSlipDeg) {
      ++fine_slipped_presses;
      fine_slipped = true;
    }
    if (p.slip_deg() > kSlipDeg) {
      ++slipped_presses;
      slipped = true;
    }
    if (p.error_deg > p.uncertainty_deg + kEstimateResolutionDeg) ++error_beyond_uncertainty;
    if (p.error_deg >= kEstimateBoundDeg && p.trusted) ++trusted_beyond_bound;
    trusted_presses += p.trusted ? 1 : 0;
    const bool seen = p.saw(Event::slip);
    if (p.slip_deg() > kSlipDeg || p.true_slip_mm > kSlidMm) {
      ++slips_to_find;
      slips_found += seen ? 1 : 0;
      for (int k = 1; k < kSlipKinds; ++k) found_by_kind[k] += p.saw(static_cast<SlipKind>(k)) ? 1 : 0;
    } else if (seen && p.slip_deg() <= kFineSlipDeg && p.true_slip_mm <= kStillMm) {
      ++false_alarms;
      for (int k = 1; k < kSlipKinds; ++k) false_alarms_by_kind[k] += p.saw(static_cast<SlipKind>(k)) ? 1 : 0;
    }
  }
  slipped_episodes += slipped ? 1 : 0;
  fine_slipped_episodes += fine_slipped ? 1 : 0;
}

void Figures::add(const EpisodePlan& plan, const EpisodeResult& result) {
  by_family[static_cast<std::size_t>(plan.family)].add(result);
  const int mass_band = band_of(kMassBandsG, plan.scenario.object.mass_kg * 1000.0);
  if (mass_band >= 0) by_mass[static_cast<std::size_t>(mass_band)].add(result);
  const int mu_band = band_of(kMuBands, plan.scenario.object.mu_true);
  if (mu_band >= 0) by_mu[static_cast<std::size_t>(mu_band)].add(result);
  all.add(result);
  ++episodes;
  FamilyFigures& family = families[static_cast<std::size_t>(plan.family)];
  ++family.episodes;
  presses += result.presses_made;
  turns_executed += result.turns_executed;
  simulated_s += result.simulated_s;
  for (std::size_t i = 0; i < refusals.size(); ++i) refusals[i] += result.refusals[i];
  if (result.ending == Ending::not_grasped || result.ending == Ending::dropped_closing) {
    ++(result.ending == Ending::not_grasped ? not_grasped : dropped_closing);
    return;
  }
  if (result.ending == Ending::not_carried) {
    ++not_carried;
    return;
  }
  ++grasped;
  if (result.ending == Ending::fell || result.ending == Ending::fell_at_release) {
    ++falls;
    ++family.falls;
  }
  if (result.ending == Ending::fell_at_release) ++fell_at_release;
  if (result.ending == Ending::stuck) ++stuck;
  max_pad_force_n.push_back(result.max_pad_force_n);
  max_pad_peak_n.push_back(result.max_pad_peak_n);
  error_deg.insert(error_deg.end(), result.error_deg.begin(), result.error_deg.end());
  const auto worst = std::max_element(result.error_deg.begin(), result.error_deg.end());
  if (worst != result.error_deg.end() && *worst >= kEstimateBoundDeg) ++episodes_beyond_bound;
  if (worst != result.error_deg.end() && *worst > worst_error_deg) {
    worst_error_deg = *worst;
    worst_error_episode = plan.index;
    worst_error_press = static_cast<int>(worst - result.error_deg.begin()) + 1;
    worst_error_plan = describe(plan);
  }
  family.ccw_reached_deg.push_back(result.max_rotation_deg);
  family.cw_reached_deg.push_back(result.min_rotation_deg);
}

namespace {

void print_row(std::FILE* out, const std::string& name, Row row) {
  if (row.episodes == 0) return;
  const double p95 = percentile(row.error_deg, 95.0);
  const double max = percentile(row.error_deg, 100.0);
  std::fprintf(out, "    %-14s %5d %6d %4d+%-4d %5d %5d %6.2f° / %5.1f° %6d %5d %8d / %-5d %7d", name.c_str(),
               row.episodes, row.grasped, row.falls, row.fell_at_release,
               row.dropped_closing + row.not_grasped + row.not_carried, row.beyond_bound, p95, max,
               row.slipped_episodes, row.fine_slipped_episodes, row.slipped_presses, row.fine_slipped_presses,
               row.presses_judged);
  std::fprintf(out, " %6d / %-6d %6.2f\n", row.slips_found, row.slips_to_find,
               row.presses_judged > 0 ? 1000.0 * row.false_alarms / row.presses_judged : 0.0);
}

std::string band_name(const std::array<double, 4>& edges, int band, const char* format) {
  char text[48];
  std::snprintf(text, sizeof text, format, edges[static_cast<std::size_t>(band)],
                edges[static_cast<std::size_t>(band) + 1]);
  return text;
}

/// Falls, estimate error and slips by family, mass band and μ_true band.
void print_breakdown(std::FILE* out, const Figures& f) {
  std::fprintf(out,
               "  by family, mass and mu_true: falls while turning + when the hand-over let go; not held: dropped\n"
               "  while closing, not grasped or never carried; slips: presses while held whose true and estimated "
               "rotation over\n"
               "  the press differ by more than %.1f° (%.1f°), and the episodes with one; the slip detector: presses\n"
               "  that slipped (%.1f°, or %.1f mm along a pad by the truth) in which the core saw a slip, and slips\n"
               "  it saw per 1,000 presses in which nothing slipped (under %.1f° and %.2f mm)\n",
               kSlipDeg, kFineSlipDeg, kSlipDeg, kSlidMm, kFineSlipDeg, kStillMm);
  std::fprintf(out, "    %-14s %5s %6s %9s %5s %5s %16s %6s %5s %16s %7s %15s %10s\n", "", "eps", "held", "falls",
               "unheld", ">2°", "err p95 / max", "slip1", "slip½", "presses >1/>½", "judged", " seen / slipped",
               "false/1000");
  for (int k = 0; k < kObjectFamilies; ++k) {
    print_row(out, to_string(static_cast<ObjectFamily>(k)), f.by_family[static_cast<std::size_t>(k)]);
  }
  for (int b = 0; b < kBands; ++b)
    print_row(out, band_name(kMassBandsG, b, "%.0f-%.0f g"), f.by_mass[static_cast<std::size_t>(b)]);
  for (int b = 0; b < kBands; ++b)
    print_row(out, band_name(kMuBands, b, "mu %.2f-%.2f"), f.by_mu[static_cast<std::size_t>(b)]);
  print_row(out, "all", f.all);
}

}  // namespace

void print(std::FILE* out, const char* title, Figures f, double wall_s, int jobs) {
  std::fprintf(out, "%s\n", title);
  std::fprintf(out,
               "  episodes:            %d (held %d; not grasped %d, dropped while closing %d, grasped but never "
               "carried %d; stuck %d)\n",
               f.episodes, f.grasped, f.not_grasped, f.dropped_closing, f.not_carried, f.stuck);
  std::fprintf(out, "  presses:             %d (turns executed %d)\n", f.presses, f.turns_executed);
  std::fprintf(out, "  falls:               %d of %d held; 95%% upper bound on the fall rate %.4f\n", f.falls,
               f.grasped, upper_bound_95(f.falls, f.grasped));
  if (f.fell_at_release > 0) {
    std::fprintf(out, "                       (%d while turning, %d when the hand-over let go, before any press)\n",
                 f.falls - f.fell_at_release, f.fell_at_release);
  }
  const std::size_t samples = f.error_deg.size();
  const double p50 = percentile(f.error_deg, 50.0);
  const double p95 = percentile(f.error_deg, 95.0);
  const double max = percentile(f.error_deg, 100.0);
  std::fprintf(out, "  estimate error:      p50 %.3f°, p95 %.3f°, max %.3f° (%zu presses while grasped)\n", p50, p95,
               max, samples);
  std::fprintf(out, "  beyond %.0f°:           %d of %d held episodes, after some press\n", kEstimateBoundDeg,
               f.episodes_beyond_bound, f.grasped);
  const Row& all = f.all;
  std::fprintf(out,
               "  estimate honesty:    error beyond its reported uncertainty (+%.2f°) after %d presses (%.2f%%); "
               "%.0f° or more off while trusted after %d; trusted after %.1f%%\n",
               kEstimateResolutionDeg, all.error_beyond_uncertainty,
               all.presses_judged > 0 ? 100.0 * all.error_beyond_uncertainty / all.presses_judged : 0.0,
               kEstimateBoundDeg, all.trusted_beyond_bound,
               all.presses_judged > 0 ? 100.0 * all.trusted_presses / all.presses_judged : 0.0);
  std::fprintf(out,
               "  slip detector:       saw %d of the %d presses that slipped (%.0f° or %.1f mm by the truth); "
               "%.2f false alarms per 1,000 presses\n",
               all.slips_found, all.slips_to_find, kSlipDeg, kSlidMm,
               all.presses_judged > 0 ? 1000.0 * all.false_alarms / all.presses_judged : 0.0);
  std::fprintf(out, "    by how it showed:  ");
  for (int k = 1; k < kSlipKinds; ++k) {
    std::fprintf(out, "%s%s %d seen, %d false", k > 1 ? "; " : "", to_string(static_cast<SlipKind>(k)),
                 all.found_by_kind[static_cast<std::size_t>(k)], all.false_alarms_by_kind[static_cast<std::size_t>(k)]);
  }
  std::fprintf(out, "\n");
  const double max_grip_n = ManipulationParams{}.max_grip_force_n;
  const auto above = std::count_if(f.max_pad_force_n.begin(), f.max_pad_force_n.end(),
                                   [&](double force_n) { return force_n > max_grip_n; });
  std::fprintf(out,
               "  pad force, most:     p50 %.2f N, p95 %.2f N, max %.2f N over held episodes, sustained over 10 ms "
               "(truth); above max_grip_force_n (%.1f N) in %ld; one physics step's peak p95 %.2f N, max %.2f N\n",
               percentile(f.max_pad_force_n, 50.0), percentile(f.max_pad_force_n, 95.0),
               percentile(f.max_pad_force_n, 100.0), max_grip_n, static_cast<long>(above),
               percentile(f.max_pad_peak_n, 95.0), percentile(f.max_pad_peak_n, 100.0));
  if (f.worst_error_episode >= 0) {
    std::fprintf(out, "  largest error:       episode %d, after press %d while grasped: %s\n", f.worst_error_episode,
                 f.worst_error_press, f.worst_error_plan.c_str());
  }
  std::fprintf(out, "  refusals:           ");
  for (std::size_t i = 0; i < f.refusals.size(); ++i) {
    if (f.refusals[i] > 0) std::fprintf(out, " %s %ld", to_string(static_cast<Refusal>(i)), f.refusals[i]);
  }
  std::fprintf(out, "\n  rotation reached (true, from the grasp; median and extreme over episodes):\n");
  std::fprintf(out, "    %-12s %8s %6s %18s %18s\n", "object", "episodes", "falls", "ccw median / max",
               "cw median / min");
  for (int k = 0; k < kObjectFamilies; ++k) {
    if (f.families[static_cast<std::size_t>(k)].episodes == 0) continue;  // v1 draws five families
    FamilyFigures& family = f.families[static_cast<std::size_t>(k)];
    const double ccw_median = percentile(family.ccw_reached_deg, 50.0);
    const double ccw_max = percentile(family.ccw_reached_deg, 100.0);
    const double cw_median = percentile(family.cw_reached_deg, 50.0);
    const double cw_min = percentile(family.cw_reached_deg, 0.0);
    std::fprintf(out, "    %-12s %8d %6d %8.1f° / %5.1f° %8.1f° / %5.1f°\n", to_string(static_cast<ObjectFamily>(k)),
                 family.episodes, family.falls, ccw_median, ccw_max, cw_median, cw_min);
  }
  print_breakdown(out, f);
  std::fprintf(
      out, "  rate:                %.2f episodes/s on %d jobs, %.1f× real time in all (%.0f s simulated in %.0f s)\n",
      f.episodes / wall_s, jobs, f.simulated_s / wall_s, f.simulated_s, wall_s);
}

}  // namespace sdh::robustness
