// SPDX-License-Identifier: Apache-2.0
#pragma once
// The command server's limits as the configuration's [socket] gives them; who may control is
// looked up by the caller (it needs the group database).

#include "command_server.hpp"
#include "config.hpp"

namespace sdh::daemon {

ServerSettings socket_settings(const DaemonConfig& config);

}  // namespace sdh::daemon
