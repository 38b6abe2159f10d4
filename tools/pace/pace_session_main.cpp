// SPDX-License-Identifier: Apache-2.0
// sdh-pace-session: the main job's operator session on the emulated hand in lockstep (the
// daemon's control tick against the whole emulator on one simulated clock, no bus): close, turn
// counter-clockwise until five presses in a row are refused at a limit, clockwise the same way,
// eight presses back, twenty alternating, open, each press as soon as the last step has settled.
// Every tick's telemetry goes out as the daemon's JSON line, for scripts/pace's breakdown of
// each turn step's stages (the "pace" object); a last line says how fast the joint link
// exchanged.

#include "lockstep_rig.hpp"

#include "sdh/acceptance.hpp"
#include "sdh/sim/scenario.hpp"

#include <CLI/CLI.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>

using namespace sdh;
using namespace sdh::daemon;

namespace {

bool limit(Refusal r) { return acceptance::is_limit_refusal(to_string(r)); }

struct Session {
  lockstep::LockstepRig& rig;
  int presses = 0;

  bool settled() const {
    return rig.state() == State::grasp && rig.control->queued_steps() == 0 && !std::isnan(rig.telemetry().pace.ready_s);
  }

  /// One press of one step; its refusal, or none when it ran.
  Refusal press(Verb verb) {
    const std::uint64_t before = rig.telemetry().pace.step;
    const auto reply = rig.request(verb, 1);
    if (!reply || !reply->ok) return Refusal::busy;
    ++presses;
    rig.run_until(10.0, [&] { return rig.telemetry().pace.step > before && settled(); });
    return rig.telemetry().pace.refused ? rig.control->last_outputs().refusal : Refusal::none;
  }

  void to_limit(Verb verb, int max_presses) {
    int in_a_row = 0;
    for (int i = 0; i < max_presses && in_a_row < 5; ++i) {
      const Refusal r = press(verb);
      if (r == Refusal::none)
        in_a_row = 0;
      else if (limit(r))
        ++in_a_row;
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The main job's operator session in lockstep, every tick's telemetry as a JSON line"};
  std::string scenario_path;
  std::string out_path;
  int max_presses = 400;
  app.add_option("--scenario", scenario_path, "the emulator's scenario file")->required();
  app.add_option("--telemetry", out_path, "where the JSON lines go")->required();
  app.add_option("--max-presses", max_presses, "presses to reach a limit before giving up (default 400)");
  CLI11_PARSE(app, argc, argv);

  std::FILE* out = std::fopen(out_path.c_str(), "w");
  if (out == nullptr) {
    std::fprintf(stderr, "sdh-pace-session: cannot write %s\n", out_path.c_str());
    return 1;
  }
  lockstep::LockstepRig rig(sim::load_scenario(scenario_path));
  std::array<char, kMaxJsonBytes> line{};
  rig.after_tick = [&] {
    const std::size_t n = write_json_line(rig.telemetry(), line);
    std::fwrite(line.data(), 1, n, out);
  };
  Session session{rig};
  if (!rig.run_until(20.0, [&] { return rig.control->ready(); })) {
    std::fprintf(stderr, "sdh-pace-session: the links did not come up\n");
    return 1;
  }
  const auto closed = rig.request(Verb::close);
  if (!closed || !closed->ok || !rig.run_until(20.0, [&] { return rig.state() == State::grasp; })) {
    std::fprintf(stderr, "sdh-pace-session: no grasp\n");
    return 1;
  }
  rig.run_for(0.5);
  const double start_s = rig.now_s;
  const std::uint64_t exchanges_before = rig.control->joint_link().exchange().counters().completed;
  session.to_limit(Verb::ccw, max_presses);
  session.to_limit(Verb::cw, 2 * max_presses);
  for (int i = 0; i < 8; ++i) session.press(Verb::ccw);
  for (int i = 0; i < 20; ++i) session.press(i % 2 == 0 ? Verb::ccw : Verb::cw);
  const double turning_s = rig.now_s - start_s;
  const double exchanges =
      static_cast<double>(rig.control->joint_link().exchange().counters().completed - exchanges_before);
  const bool fell = rig.dropped();
  rig.request(Verb::open);
  rig.run_for(2.0);
  std::fclose(out);
  std::printf("sdh-pace-session: %d presses in %.1f s of simulated time, the joint link %.0f exchanges/s%s\n",
              session.presses, turning_s, exchanges / turning_s, fell ? " (the object fell)" : "");
  return 0;
}
