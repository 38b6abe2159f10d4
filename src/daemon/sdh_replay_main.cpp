// SPDX-License-Identifier: Apache-2.0
// sdh-replay: runs a flight recorder dump (README "Flight recorder") back through the
// manipulation core and compares every output of every step with the recorded one, bit for bit.
//
//   sdh-replay FILE... [--verbose] | --help | --version
//
// Exit status: 0 when every file replays identically, 1 when one differs (the first difference
// is printed: its tick, field and both values), 2 for a bad command line or a file that is not a
// dump this build can read.
#include "flight_file.hpp"

#include "sdh/cli/parse.hpp"
#include "sdh/version.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>
#include <vector>

namespace {

using namespace sdh;
using namespace sdh::daemon;

const char* cause_name(std::uint32_t cause) {
  if (cause >= 1 && cause <= 3) return to_string(static_cast<DumpCause>(cause));
  return "unknown";
}

int replay_file(const std::string& path, bool verbose) {
  std::string error;
  const std::optional<FlightDump> dump = read_dump(path, error);
  if (!dump) {
    std::fprintf(stderr, "sdh-replay: %s\n", error.c_str());
    return 2;
  }
  const FileHeader& h = dump->header;
  if (verbose) {
    const double span_s = dump->records.empty() ? 0.0 : dump->records.back().now_s - dump->records.front().now_s;
    std::printf("%s: written by sdh-teleopd %.16s on %s, %llu records from tick %llu (%.2f s at %g Hz), %s\n",
                path.c_str(), h.program_version, cause_name(h.cause), static_cast<unsigned long long>(h.record_count),
                static_cast<unsigned long long>(h.first_tick), span_s, h.loop_rate_hz,
                dump->core ? "from the core's recorded state" : "from a fresh core");
  }
  const ReplayResult r = replay(*dump);
  if (r.identical) {
    std::printf("%s: %zu ticks replayed, %zu core steps: identical\n", path.c_str(), r.records, r.steps);
    return 0;
  }
  std::printf("%s: differs at tick %llu (record %zu, after %zu identical core steps): %s recorded %s, replayed %s\n",
              path.c_str(), static_cast<unsigned long long>(r.tick), r.record, r.steps - 1, r.field.c_str(),
              r.recorded.c_str(), r.replayed.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> files;
  bool verbose = false;
  CLI::App app{
      "Runs flight recorder dumps of sdh-teleopd back through the manipulation core and compares every "
      "output with the recorded one, bit for bit.",
      "sdh-replay"};
  // Checked after parsing rather than by CLI11, which would name a missing FILE before an unknown option.
  app.add_option("FILE", files, "dumps written by sdh-teleopd (recorder.directory)")->type_name("FILE");
  app.add_flag("--verbose", verbose, "say what each dump holds before replaying it");
  app.footer(
      "Exit status: 0 when every file replays identically, 1 when one differs (its first difference is printed), 2 "
      "for a bad command line or a file this build cannot read.");
  app.set_version_flag("--version", std::string("sdh-replay ") + sdh::kVersion, "print the version and exit");
  if (const std::optional<int> exit_status = sdh::cli::parse_or_exit_status(app, argc, argv, "sdh-replay")) {
    return *exit_status;
  }
  if (files.empty()) {
    std::fputs("sdh-replay: FILE is required\nRun with --help for more information.\n", stderr);
    return 2;
  }
  int status = 0;
  for (const std::string& file : files) status = std::max(status, replay_file(file, verbose));
  return status;
}
