// SPDX-License-Identifier: Apache-2.0
// Runs the manipulation core on a scripted operator session against the quasi-static plant and
// prints what it does: every state change, event and refusal, and a summary.
//
//   sdh-core-scenario [--width MM] [--tilts DEG DEG] [--quiet]

#include "scenario.hpp"

#include "sdh/codes.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>

using namespace sdh;
using namespace sdh::test;

namespace {

int usage() {
  std::fprintf(stderr,
               "usage: sdh-core-scenario [--width MM] [--tilts DEG DEG] [--quiet]\n"
               "  --width MM        slab width between the pads (default 30)\n"
               "  --tilts DEG DEG   tilt of the face each finger meets, from vertical (default 3 -2)\n"
               "  --quiet           print the summary only\n");
  return 2;
}

bool parse_number(const char* text, double lo, double hi, double& out) {
  char* end = nullptr;
  out = std::strtod(text, &end);
  return end != text && *end == '\0' && out >= lo && out <= hi;
}

}  // namespace

int main(int argc, char** argv) {
  SlabObject object;
  object.face_tilt_rad = {deg_to_rad(3.0), deg_to_rad(-2.0)};
  bool quiet = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quiet")) {
      quiet = true;
    } else if (!std::strcmp(argv[i], "--width") && i + 1 < argc) {
      if (!parse_number(argv[++i], 5.0, 80.0, object.width_mm)) {
        std::fprintf(stderr, "sdh-core-scenario: --width: '%s' is not a width in [5, 80] mm\n", argv[i]);
        return 2;
      }
    } else if (!std::strcmp(argv[i], "--tilts") && i + 2 < argc) {
      for (int f = 0; f < 2; ++f) {
        double tilt_deg = 0.0;
        if (!parse_number(argv[++i], -20.0, 20.0, tilt_deg)) {
          std::fprintf(stderr, "sdh-core-scenario: --tilts: '%s' is not a tilt in [-20, 20] degrees\n", argv[i]);
          return 2;
        }
        object.face_tilt_rad[f] = deg_to_rad(tilt_deg);
      }
    } else {
      return usage();
    }
  }

  const std::vector<Presses> session = {
      {Command::close, 1},   {Command::turn_ccw, 100}, {Command::turn_cw, 200}, {Command::turn_ccw, 1},
      {Command::turn_cw, 1}, {Command::turn_ccw, 1},   {Command::turn_cw, 1},   {Command::open, 1},
  };
  std::printf("sdh-core-scenario: slab %.1f mm wide, faces tilted %.1f° and %.1f°, 100 Hz\n", object.width_mm,
              rad_to_deg(object.face_tilt_rad[0]), rad_to_deg(object.face_tilt_rad[1]));
  std::printf("session: close, ccw x100, cw x200, ccw cw ccw cw, open\n\n");
  std::printf("%6s %8s %-9s %-8s %-15s %-16s %8s %8s %7s\n", "step", "time_s", "last_key", "state", "event", "refusal",
              "phi_deg", "true_deg", "F_N");

  Refusal last_refusal = Refusal::none;
  Command last_key = Command::none;
  int turns = 0;
  const double tick_s = 0.01;
  const ScenarioSummary s = run_scenario(CoreConfig{}, object, session, tick_s, [&](const ScenarioStep& st) {
    const Outputs& o = st.out;
    if (st.pressed != Command::none) last_key = st.pressed;
    // Print what an operator would want to know: events, each change of refusal reason, and
    // progress every fourth executed turn (1°), not every tick.
    bool print = false;
    if (o.event == Event::turn_started) {
      print = ++turns % 4 == 0;
      last_refusal = Refusal::none;
    } else if (o.event == Event::turn_refused) {
      print = o.refusal != last_refusal;
      last_refusal = o.refusal;
    } else {
      print = o.event != Event::none && o.event != Event::move_done;
    }
    if (print && !quiet) {
      std::printf("%6d %8.2f %-9s %-8s %-15s %-16s %8.3f %8.3f %7.2f\n", st.step, st.step * tick_s, to_string(last_key),
                  to_string(o.state), to_string(o.event), to_string(o.refusal), rad_to_deg(o.orientation_rad),
                  rad_to_deg(st.true_orientation_rad), o.grasp_force_n);
    }
  });

  std::printf("\nsummary\n");
  std::printf("  grasped:               %s\n", s.grasped ? "yes" : "no");
  std::printf("  fell:                  %s\n", s.dropped ? "YES" : "no");
  std::printf("  turns executed:        %d (every one passed the friction check: %s)\n", s.executed_turns,
              s.every_move_passed_friction ? "yes" : "NO");
  std::printf("  turns refused:         %d (friction %d, joint limit %d, unreachable %d)\n", s.refused_turns,
              s.refusals[static_cast<int>(Refusal::friction)], s.refusals[static_cast<int>(Refusal::joint_limit)],
              s.refusals[static_cast<int>(Refusal::unreachable)]);
  std::printf("  rotation reached:      %+.2f° counter-clockwise, %+.2f° clockwise\n",
              rad_to_deg(s.max_orientation_rad), rad_to_deg(s.min_orientation_rad));
  std::printf("  estimate error (max):  %.2e° (this plant does not roll the contacts)\n",
              rad_to_deg(s.max_estimate_error_rad));
  return s.grasped && !s.dropped ? 0 : 1;
}
