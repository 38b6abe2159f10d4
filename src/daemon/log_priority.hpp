// SPDX-License-Identifier: Apache-2.0
#pragma once
// The syslog priorities of the daemon's log entries (journal_log.hpp says which is for what).

#include <cstdint>

namespace sdh::daemon {

/// The syslog priorities the daemon uses, with syslog's values (LOG_ERR ... LOG_DEBUG).
enum class LogPriority : std::uint8_t { err = 3, warning = 4, notice = 5, info = 6, debug = 7 };

}  // namespace sdh::daemon
