// SPDX-License-Identifier: Apache-2.0
#pragma once
// sdh-teleop's interactive mode: the full-screen view, the keys as commands, and the
// connection kept up — lost, it is retried with back-off while the view says so.

#include "client_options.hpp"

#include <ostream>

namespace sdh::client {

/// Runs until q, SIGINT or SIGTERM, the terminal restored afterwards. Returns an exit status;
/// `err` gets why the view could not start.
int run_interactive(const ClientOptions& options, std::ostream& err);

}  // namespace sdh::client
