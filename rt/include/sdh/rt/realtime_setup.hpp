// SPDX-License-Identifier: Apache-2.0
#pragma once
// Making the calling thread fit for real-time work, and saying what could not be done.
//
// - SCHED_FIFO at the configured priority: the control tick must preempt everything else.
// - Optional CPU affinity: keeps the thread off cores that take interrupts or other work.
// - mlockall(MCL_CURRENT | MCL_FUTURE): a page fault on the control path costs milliseconds.
// - A heap reserve, touched once and kept by the allocator (M_TRIM_THRESHOLD, M_MMAP_MAX), so
//   that non-real-time threads that allocate later do not fault pages in under the RT thread.
// - Stack prefault: the RT thread's first deep call would otherwise fault its stack in.
//
// Mode enforce refuses to start when any of it fails (a production PC); warn reports and goes
// on (a developer's machine); ignore does not try (tests, unprivileged CI).

#include <cstddef>
#include <string>

namespace sdh::rt {

enum class RealtimeMode { enforce, warn, ignore };

struct RealtimeSettings {
  RealtimeMode mode = RealtimeMode::warn;
  int priority = 80;  ///< SCHED_FIFO, 1–99
  int cpu = -1;       ///< pin to this CPU; -1: leave the affinity alone
  std::size_t heap_reserve_bytes = 16u << 20;
  std::size_t stack_prefault_bytes = 256u << 10;
};

struct RealtimeReport {
  bool ok = true;  ///< false only in enforce mode, when something failed
  bool fifo = false;
  bool pinned = false;
  bool memory_locked = false;
  std::string problems;  ///< one line per thing that failed, with the system's reason and a fix
};

/// Applies `settings` to the calling thread and process. Start-up only: it allocates.
RealtimeReport apply_realtime_settings(const RealtimeSettings& settings);

}  // namespace sdh::rt
