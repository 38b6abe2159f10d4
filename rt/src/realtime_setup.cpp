#include "sdh/rt/realtime_setup.hpp"

#include <malloc.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <vector>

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
    report.memory_locked = true;
    // Keep freed memory in the process and serve large blocks from the heap, so the reserve
    // below stays mapped and locked.
    ::mallopt(M_TRIM_THRESHOLD, -1);
    ::mallopt(M_MMAP_MAX, 0);
    std::vector<unsigned char> reserve(settings.heap_reserve_bytes);
    for (std::size_t i = 0; i < reserve.size(); i += 4096) reserve[i] = 1;
  } else {
    note(report, "mlockall", errno, "raise LimitMEMLOCK= or grant CAP_IPC_LOCK");
  }
  prefault_stack(settings.stack_prefault_bytes);

  report.ok = settings.mode != RealtimeMode::enforce || report.problems.empty();
  return report;
}

}  // namespace sdh::rt
