// SPDX-License-Identifier: Apache-2.0
// The robustness figures: seeded randomized episodes on the daemon and the emulator in lockstep,
// run in parallel, summarised; then the control experiment, the same episodes with the friction
// check, the pad-edge bound and slip handling off. Exits 1 when an object fell in the main run.
//
//   sdh-robustness [--draw v1|wide] [--episodes N] [--first I] [--seed S] [--jobs J] [--control-episodes M]
//                  [--no-friction-check] [--no-pad-edge] [--no-slip-handling] [--press-log FILE] [--verbose]

#include "figures.hpp"
#include "press_log.hpp"
#include "sdh/cli/checks.hpp"
#include "sdh/cli/parse.hpp"
#include "sdh/version.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <map>
#include <string>
#include <thread>
#include <vector>

using namespace sdh::robustness;

namespace {

struct Run {
  std::vector<EpisodePlan> plans;
  std::vector<EpisodeResult> results;
  double wall_s = 0.0;
};

/// Each job takes the next episode not yet taken; results land at their episode's index, so the
/// figures do not depend on the number of jobs.
Run run_all(const std::vector<EpisodePlan>& plans, const EpisodeOptions& options, int jobs) {
  Run run{plans, std::vector<EpisodeResult>(plans.size()), 0.0};
  const auto start = std::chrono::steady_clock::now();
  std::atomic<std::size_t> next{0};
  {
    std::vector<std::jthread> workers;
    for (int j = 0; j < jobs; ++j) {
      workers.emplace_back([&] {
        for (std::size_t i = next++; i < plans.size(); i = next++) run.results[i] = run_episode(plans[i], options);
      });
    }
  }
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

/// Every episode that did not complete, or whose estimate left kEstimateBoundDeg, is listed, so
/// that it can be looked at again.
Figures figures_of(const Run& run, bool verbose) {
  Figures figures;
  for (std::size_t i = 0; i < run.plans.size(); ++i) {
    const EpisodeResult& r = run.results[i];
    figures.add(run.plans[i], r);
    const double max_error_deg = r.error_deg.empty() ? 0.0 : *std::max_element(r.error_deg.begin(), r.error_deg.end());
    if (verbose || r.ending != Ending::completed || max_error_deg >= kEstimateBoundDeg) {
      std::printf("  episode %d: %s after %d presses (%d turned, last event %s, estimate error max %.2f°",
                  run.plans[i].index, to_string(r.ending), r.presses_made, r.turns_executed,
                  sdh::to_string(r.last_event), max_error_deg);
      if (run.plans[i].draw != Draw::v1) {
        // Where the pads held it at the grasp, when the hand-over let go, and the slips.
        const GraspContact& g = r.at_grasp;
        int slipped = 0;
        double worst_slip_deg = 0.0;
        for (const PressRecord& p : r.press_records) {
          slipped += p.slip_deg() > kSlipDeg ? 1 : 0;
          worst_slip_deg = std::max(worst_slip_deg, p.slip_deg());
        }
        std::printf(
            "; at the grasp distal %.2f/%.2f N at %.1f/%.1f mm, proximal %.2f/%.2f N, let go %+.2f s; "
            "%d presses slipped > %.0f°, worst %.2f°",
            g.distal_n[0], g.distal_n[1], g.distal_along_mm[0], g.distal_along_mm[1], g.proximal_n[0], g.proximal_n[1],
            r.released_after_grasp_s, slipped, kSlipDeg, worst_slip_deg);
      }
      std::printf(") — %s\n", describe(run.plans[i]).c_str());
    }
  }
  return figures;
}

}  // namespace

int main(int argc, char** argv) {
  int episodes = 1000;
  int first = 0;
  std::uint64_t seed = 1;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  int control_episodes = 100;
  bool verbose = false;
  std::string press_log;
  Draw draw = Draw::wide;
  CLI::App app{"Seeded randomized grasp-and-turn episodes on the emulated hand, and the robustness figures",
               "sdh-robustness"};
  app.set_version_flag("--version", std::string("sdh-robustness ") + sdh::kVersion, "print the version and exit");
  app.add_option("--episodes", episodes, "episodes with the friction check on")->check(sdh::cli::range(1, 1000000));
  app.add_option("--first", first, "the first episode's index, to look at one again")->check(sdh::cli::at_least(0));
  app.add_option("--seed", seed, "the episode set: the same seed draws the same episodes");
  app.add_option("--jobs", jobs, "episodes run at once (default: the number of cores)")->check(sdh::cli::range(1, 256));
  app.add_option("--control-episodes", control_episodes,
                 "the first episodes run again with the friction check, the pad-edge bound and slip handling off "
                 "(0: none)")
      ->check(sdh::cli::range(0, 1000000));
  app.add_flag("--verbose", verbose, "one line per episode");
  app.add_option("--press-log", press_log,
                 "write one CSV row per judged press of the main run to this file (what the core's uncertainty "
                 "is made of, what it reported, the truth's error), to fit the uncertainty model offline");
  // One protection off in the main run shows what it buys (the control turns all of them off).
  EpisodeOptions protections;
  app.add_flag("!--no-friction-check", protections.enforce_friction_check, "the main run without the friction check");
  app.add_flag("!--no-pad-edge", protections.enforce_pad_edge, "the main run without the pad-edge bound");
  app.add_flag("!--no-slip-handling", protections.enforce_slip_handling,
               "the main run without acting on slips (they are still seen and counted) and without the carry grip");
  const std::map<std::string, Draw> draws{{"v1", Draw::v1}, {"wide", Draw::wide}};
  app.add_option("--draw", draw,
                 "the episode set: wide (default; nine families, 12–56 mm, 15–300 g, mu 0.40–0.9, the "
                 "hand-over that waits for the weight) or v1 (the first draw, as its figures were measured)")
      ->transform(CLI::CheckedTransformer(draws, CLI::ignore_case));
  app.footer(
      "Exit status: 0 when no object fell in the main run, 1 when one did, 2 for a bad command line or a press log "
      "that "
      "cannot be written.");
  if (const std::optional<int> exit_status = sdh::cli::parse_or_exit_status(app, argc, argv, "sdh-robustness")) {
    return *exit_status;
  }

  // Opened before the run, so that a path that cannot be written fails at once.
  std::FILE* log = nullptr;
  if (!press_log.empty() && (log = std::fopen(press_log.c_str(), "w")) == nullptr) {
    std::fprintf(stderr, "sdh-robustness: --press-log: cannot write %s\n", press_log.c_str());
    return 2;
  }

  std::vector<EpisodePlan> plans;
  for (int i = 0; i < std::max(episodes, control_episodes); ++i) plans.push_back(plan_episode(seed, first + i, draw));
  const std::vector<EpisodePlan> checked(plans.begin(), plans.begin() + episodes);
  const std::vector<EpisodePlan> control(plans.begin(), plans.begin() + control_episodes);

  std::printf("seed %llu, %d episodes, %d jobs, draw %s\n", static_cast<unsigned long long>(seed), episodes, jobs,
              to_string(draw));
  if (!protections.enforce_friction_check || !protections.enforce_pad_edge || !protections.enforce_slip_handling) {
    std::printf("the main run without:%s%s%s\n", protections.enforce_friction_check ? "" : " the friction check",
                protections.enforce_pad_edge ? "" : " the pad-edge bound",
                protections.enforce_slip_handling ? "" : " slip handling");
  }
  const Run run = run_all(checked, protections, jobs);
  if (log != nullptr) {
    write_press_log_header(log);
    for (std::size_t i = 0; i < run.plans.size(); ++i) write_press_log_rows(log, run.plans[i], run.results[i]);
    if (std::fclose(log) != 0) {
      std::fprintf(stderr, "sdh-robustness: --press-log: writing %s failed\n", press_log.c_str());
      return 2;
    }
  }
  Figures figures = figures_of(run, verbose);
  const bool all_on =
      protections.enforce_friction_check && protections.enforce_pad_edge && protections.enforce_slip_handling;
  print(stdout, all_on ? "with every protection (the controller as it ships)" : "with the protections named above off",
        figures, run.wall_s, jobs);
  std::fflush(stdout);  // the main figures stand on their own while the control runs

  if (control_episodes > 0) {
    const EpisodeOptions off{
        .enforce_friction_check = false, .enforce_pad_edge = false, .enforce_slip_handling = false};
    const Run control_run = run_all(control, off, jobs);
    print(stdout, "control: the same episodes with the friction check, the pad-edge bound and slip handling off",
          figures_of(control_run, verbose), control_run.wall_s, jobs);
  }
  return figures.falls == 0 ? 0 : 1;
}
