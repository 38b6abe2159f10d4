// SPDX-License-Identifier: Apache-2.0
// sdh-teleop: the operator's client of sdh-teleopd. One command for scripts, the telemetry as
// JSON lines or CSV, or with no command the full-screen view driven by keys.

#include "client_options.hpp"
#include "interactive.hpp"
#include "one_shot.hpp"

#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  using namespace sdh::client;
  const std::vector<std::string> args(argv + 1, argv + argc);
  const ParsedOptions parsed = parse_client_options(args, std::getenv("SDH_TELEOP_SOCKET"));
  if (!parsed.options) {
    (parsed.exit_status == 0 ? std::cout : std::cerr) << parsed.message;
    return parsed.exit_status;
  }
  if (parsed.options->mode == Mode::interactive) return run_interactive(*parsed.options, std::cerr);
  return run_one_shot(*parsed.options, std::cout, std::cerr);
}
