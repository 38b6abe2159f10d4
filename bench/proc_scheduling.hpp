// SPDX-License-Identifier: Apache-2.0
#pragma once
// What /proc says about another process's real-time settings: each thread's scheduling policy,
// real-time priority and allowed CPUs, and how much of the process's memory is locked. Used to
// check that cyclictest really runs as asked, rather than taking its command line on trust.

#include <sys/types.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sdh::bench {

struct ThreadScheduling {
  pid_t tid = 0;
  int policy = 0;       ///< SCHED_OTHER, SCHED_FIFO, ... (stat field 41)
  int rt_priority = 0;  ///< 1–99 under SCHED_FIFO, 0 otherwise (stat field 40)
  std::string cpus;     ///< "Cpus_allowed_list", e.g. "1" or "0-1"
};

/// Policy and priority from a /proc/PID/task/TID/stat line. The command name in parentheses may
/// hold blanks and parentheses itself, so fields are counted from the last ')'.
std::optional<ThreadScheduling> parse_thread_stat(std::string_view stat);

/// The value of a "Name:\tvalue" line of a /proc status file, blanks trimmed; empty when absent.
std::string status_field(std::string_view status, std::string_view name);

/// True when most of the address space is locked (VmLck against VmSize), as mlockall(MCL_CURRENT
/// | MCL_FUTURE) leaves it. A process that never called it may still hold a page or two locked.
bool memory_locked(std::string_view status);

/// How a measuring thread ran, as /proc showed it.
struct ThreadSettings {
  bool fifo = false;
  int priority = 0;  ///< SCHED_FIFO priority, when fifo
  bool memory_locked = false;
  std::string cpus;  ///< the CPUs it may run on, e.g. "1" or "0-1"
};

/// How `thread` runs, in a process whose /proc status is `process_status`.
ThreadSettings settings_of(const ThreadScheduling& thread, std::string_view process_status);

/// How the calling thread runs; nothing when /proc cannot be read.
std::optional<ThreadSettings> calling_thread_settings();

/// Every thread of `pid` as /proc shows it now; empty when the process is gone.
std::vector<ThreadScheduling> read_threads(pid_t pid);

/// The contents of /proc/PID/status; empty when the process is gone.
std::string read_status(pid_t pid);

}  // namespace sdh::bench
