// SPDX-License-Identifier: Apache-2.0
#pragma once
// sdh-teleop for scripts: one command and its reply, `watch` (the telemetry lines on stdout)
// or `record` (the telemetry as CSV). Returns an exit status of exit_status.hpp.

#include "client_options.hpp"

#include <ostream>

namespace sdh::client {

/// `options.mode` is command, watch or record. Replies and telemetry go to `out`; errors and
/// notes to `err`, each line starting with "sdh-teleop: ".
int run_one_shot(const ClientOptions& options, std::ostream& out, std::ostream& err);

}  // namespace sdh::client
