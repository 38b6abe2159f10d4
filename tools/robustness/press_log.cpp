// SPDX-License-Identifier: Apache-2.0
#include "press_log.hpp"

namespace sdh::robustness {

void write_press_log_header(std::FILE* out) {
  std::fputs(
      "episode,family,mass_g,mu_true,press,executed,refusal,turn_deg,cone_use,slip_seen,slip_seen_mm,"
      "force_adjusted,estimated_deg,true_deg,uncertainty_deg,trusted,error_deg\n",
      out);
}

void write_press_log_rows(std::FILE* out, const EpisodePlan& plan, const EpisodeResult& result) {
  for (const PressRecord& p : result.press_records) {
    // %.9g keeps what the core computed in doubles close enough to recompute its uncertainty.
    std::fprintf(out, "%d,%s,%.9g,%.9g,%d,%d,%s,%.9g,%.9g,%d,%.9g,%d,%.9g,%.9g,%.9g,%d,%.9g\n", plan.index,
                 to_string(plan.family), plan.scenario.object.mass_kg * 1000.0, plan.scenario.object.mu_true, p.index,
                 p.saw(Event::turn_started) ? 1 : 0, p.refusal == Refusal::none ? "" : sdh::to_string(p.refusal),
                 p.turn_deg, p.cone_use, p.saw(Event::slip) ? 1 : 0, p.slip_seen_mm,
                 p.saw(Event::force_adjusted) ? 1 : 0, p.estimated_deg, p.true_deg, p.uncertainty_deg,
                 p.trusted ? 1 : 0, p.error_deg);
  }
}

}  // namespace sdh::robustness
