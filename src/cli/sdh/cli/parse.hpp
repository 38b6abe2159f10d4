// SPDX-License-Identifier: Apache-2.0
#pragma once
// Every program's command line ends the same way: --help and --version print to stdout and exit
// 0, a usage error prints to stderr after the program's name and exits 2 (CLI11's own codes are
// 100 and up).

#include <CLI/CLI.hpp>

#include <cstdio>
#include <optional>
#include <sstream>

namespace sdh::cli {

/// Parses `argv` into `app`; the status to exit with when the program is not to go on (after
/// --help, --version or a usage error), nullopt when it is.
inline std::optional<int> parse_or_exit_status(CLI::App& app, int argc, const char* const* argv, const char* program) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    std::ostringstream out;
    std::ostringstream err;
    if (app.exit(e, out, err) == 0) {
      std::fputs(out.str().c_str(), stdout);
      return 0;
    }
    std::fprintf(stderr, "%s: %s", program, err.str().c_str());
    return 2;
  }
  return std::nullopt;
}

}  // namespace sdh::cli
