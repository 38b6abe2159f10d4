#include "figures.hpp"

#include "sdh/codes.hpp"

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
    const double log_term = std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) +
                            i * std::log(p) + (n - i) * std::log1p(-p);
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

void Figures::add(const EpisodePlan& plan, const EpisodeResult& result) {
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
  ++grasped;
  if (result.ending == Ending::fell) {
    ++falls;
    ++family.falls;
  }
  if (result.ending == Ending::stuck) ++stuck;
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

void print(std::FILE* out, const char* title, Figures f, double wall_s, int jobs) {
  std::fprintf(out, "%s\n", title);
  std::fprintf(out, "  episodes:            %d (grasped %d; not grasped %d, dropped while closing %d; stuck %d)\n",
               f.episodes, f.grasped, f.not_grasped, f.dropped_closing, f.stuck);
  std::fprintf(out, "  presses:             %d (turns executed %d)\n", f.presses, f.turns_executed);
  std::fprintf(out, "  falls:               %d of %d grasped; 95%% upper bound on the fall rate %.4f\n", f.falls,
               f.grasped, upper_bound_95(f.falls, f.grasped));
  const std::size_t samples = f.error_deg.size();
  const double p50 = percentile(f.error_deg, 50.0);
  const double p95 = percentile(f.error_deg, 95.0);
  const double max = percentile(f.error_deg, 100.0);
  std::fprintf(out, "  estimate error:      p50 %.3f°, p95 %.3f°, max %.3f° (%zu presses while grasped)\n", p50, p95,
               max, samples);
  std::fprintf(out, "  beyond %.0f°:           %d of %d grasped episodes, after some press\n", kEstimateBoundDeg,
               f.episodes_beyond_bound, f.grasped);
  if (f.worst_error_episode >= 0) {
    std::fprintf(out, "  largest error:       episode %d, after press %d while grasped: %s\n", f.worst_error_episode,
                 f.worst_error_press, f.worst_error_plan.c_str());
  }
  std::fprintf(out, "  refusals:           ");
  for (std::size_t i = 0; i < f.refusals.size(); ++i) {
    if (f.refusals[i] > 0) std::fprintf(out, " %s %ld", to_string(static_cast<Refusal>(i)), f.refusals[i]);
  }
  std::fprintf(out, "\n  rotation reached (true, from the grasp; median and extreme over episodes):\n");
  std::fprintf(out, "    %-12s %8s %6s %18s %18s\n", "object", "episodes", "falls", "ccw median / max", "cw median / min");
  for (int k = 0; k < kObjectFamilies; ++k) {
    FamilyFigures& family = f.families[static_cast<std::size_t>(k)];
    const double ccw_median = percentile(family.ccw_reached_deg, 50.0);
    const double ccw_max = percentile(family.ccw_reached_deg, 100.0);
    const double cw_median = percentile(family.cw_reached_deg, 50.0);
    const double cw_min = percentile(family.cw_reached_deg, 0.0);
    std::fprintf(out, "    %-12s %8d %6d %8.1f° / %5.1f° %8.1f° / %5.1f°\n", to_string(static_cast<ObjectFamily>(k)),
                 family.episodes, family.falls, ccw_median, ccw_max, cw_median, cw_min);
  }
  std::fprintf(out, "  rate:                %.2f episodes/s on %d jobs, %.1f× real time in all (%.0f s simulated in %.0f s)\n",
               f.episodes / wall_s, jobs, f.simulated_s / wall_s, f.simulated_s, wall_s);
}

}  // namespace sdh::robustness
