// SPDX-License-Identifier: Apache-2.0
#include "sdh/rt/realtime_setup.hpp"

#include <malloc.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace sdh::rt {

namespace {

void note(RealtimeReport& report, const std::string& what, int error, const char* fix) {
  report.problems += what + ": " + std::strerror(error) + " (" + fix + ")\n";
}

// Touches `bytes` of stack so that the pages are present before the first real-time cycle.
[[gnu::noinline]] void prefault_stack(std::size_t bytes) {
  volatile unsigned char* area = static_cast<volatile unsigned char*>(alloca(bytes));
  for (std::size_t i = 0; i < bytes; i += 4096) area[i] = 0;
}

}  // namespace

RealtimeReport apply_realtime_settings(const RealtimeSettings& settings) {
  RealtimeReport report;
  if (settings.mode == RealtimeMode::ignore) return report;

  sched_param param{};
  param.sched_priority = settings.priority;
  if (const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param); error == 0) {
    report.fifo = true;
  } else {
    note(report, "SCHED_FIFO priority " + std::to_string(settings.priority), error,
         "run as the service with LimitRTPRIO= and CAP_SYS_NICE, or set realtime.mode = \"warn\"");
  }

  if (settings.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(settings.cpu, &set);
    if (const int error = pthread_setaffinity_np(pthread_self(), sizeof set, &set); error == 0) {
      report.pinned = true;
    } else {
      note(report, "CPU affinity to CPU " + std::to_string(settings.cpu), error, "choose a CPU this machine has");
    }
  }

  if (::mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    // Keep freed memory in the process and serve large blocks from the heap, so the reserve
    // below stays mapped and locked.
    ::mallopt(M_TRIM_THRESHOLD, -1);
    ::mallopt(M_MMAP_MAX, 0);
    // Under MCL_FUTURE the reserve must fit in RLIMIT_MEMLOCK too (unless CAP_IPC_LOCK). When it
    // does not, the locked process would be left without room to allocate: unlock instead.
    if (void* reserve = std::malloc(settings.heap_reserve_bytes); reserve != nullptr) {
      volatile char* pages = static_cast<volatile char*>(reserve);
      for (std::size_t i = 0; i < settings.heap_reserve_bytes; i += 4096) pages[i] = 1;
      std::free(reserve);
      report.memory_locked = true;
    } else {
      ::munlockall();
      note(report, "mlockall with a heap reserve of " + std::to_string(settings.heap_reserve_bytes >> 20) + " MiB",
           ENOMEM, "raise LimitMEMLOCK= or grant CAP_IPC_LOCK; memory left unlocked");
    }
  } else {
    note(report, "mlockall", errno, "raise LimitMEMLOCK= or grant CAP_IPC_LOCK");
  }
  prefault_stack(settings.stack_prefault_bytes);

  report.ok = settings.mode != RealtimeMode::enforce || report.problems.empty();
  return report;
}

}  // namespace sdh::rt
