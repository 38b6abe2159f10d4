// SPDX-License-Identifier: Apache-2.0
// Reading another process's real-time settings from /proc: stat lines and status files as this
// machine's kernel wrote them for cyclictest's two threads, and the calling thread live.
#include "proc_scheduling.hpp"

#include <catch2/catch.hpp>

#include <sched.h>
#include <unistd.h>

using namespace sdh::bench;

namespace {

// cyclictest -q -m -p 80 -i 1000 -a 1: its main thread, then its measuring thread.
constexpr const char* kMainStat =
    "631 (cyclictest) S 629 627 29711 0 -1 4194560 218 0 0 0 0 0 0 0 20 0 2 0 1091660 69836800 640 "
    "18446744073709551615 94283202416640 94283202443613 140736165655744 0 0 0 8192 0 18946 1 0 0 17 1 0 0 0 "
    "0 0 "
    "94283202464216 94283202467176 94284120403968 140736165661011 140736165661059 140736165661059 "
    "140736165662692 0\n";
constexpr const char* kMeasuringStat =
    "632 (cyclictest) S 629 627 29711 0 -1 4194624 33 0 0 0 2 0 0 0 -81 0 2 0 1091663 69836800 640 "
    "18446744073709551615 94283202416640 94283202443613 140736165655744 0 0 0 8192 0 18946 1 0 0 -1 1 80 1 0 "
    "0 0 "
    "94283202464216 94283202467176 94284120403968 140736165661011 140736165661059 140736165661059 "
    "140736165662692 0\n";

constexpr const char* kLockedStatus =
    "Name:\tcyclictest\nTgid:\t631\nVmPeak:\t  133736 kB\nVmSize:\t   68200 kB\nVmLck:\t   68168 kB\n"
    "VmPin:\t       0 kB\nThreads:\t2\nCpus_allowed_list:\t1\n";
// The same without -m: the kernel still counts a page as locked.
constexpr const char* kUnlockedStatus = "Name:\tcyclictest\nVmSize:\t   68200 kB\nVmLck:\t       4 kB\n";

}  // namespace

TEST_CASE("proc: a thread's policy and real-time priority from its stat line") {
  const auto main_thread = parse_thread_stat(kMainStat);
  REQUIRE(main_thread);
  CHECK(main_thread->tid == 631);
  CHECK(main_thread->policy == SCHED_OTHER);
  CHECK(main_thread->rt_priority == 0);
  const auto measuring = parse_thread_stat(kMeasuringStat);
  REQUIRE(measuring);
  CHECK(measuring->tid == 632);
  CHECK(measuring->policy == SCHED_FIFO);
  CHECK(measuring->rt_priority == 80);
}

TEST_CASE("proc: a command name with blanks and parentheses does not shift the fields") {
  std::string stat = kMeasuringStat;
  stat.replace(stat.find("(cyclictest)"), 12, "(a) b (c))");
  const auto thread = parse_thread_stat(stat);
  REQUIRE(thread);
  CHECK(thread->tid == 632);
  CHECK(thread->policy == SCHED_FIFO);
  CHECK(thread->rt_priority == 80);
}

TEST_CASE("proc: a stat line cut short or garbled gives nothing") {
  const std::string full = kMeasuringStat;
  CHECK_FALSE(parse_thread_stat(""));
  CHECK_FALSE(parse_thread_stat(full.substr(0, full.find(" 80 1 "))));
  CHECK_FALSE(parse_thread_stat("x (cyclictest) S 1"));
  std::string bad_policy = full;
  bad_policy.replace(bad_policy.find(" 80 1 "), 6, " 80 F ");
  CHECK_FALSE(parse_thread_stat(bad_policy));
}

TEST_CASE("proc: status fields, and memory locked only when most of it is") {
  CHECK(status_field(kLockedStatus, "Cpus_allowed_list") == "1");
  CHECK(status_field(kLockedStatus, "VmLck") == "68168 kB");
  CHECK(status_field(kLockedStatus, "Vm").empty());
  CHECK(status_field(kLockedStatus, "Missing").empty());
  CHECK(memory_locked(kLockedStatus));
  CHECK_FALSE(memory_locked(kUnlockedStatus));
  CHECK_FALSE(memory_locked(""));
  const ThreadSettings s = settings_of(*parse_thread_stat(kMeasuringStat), kLockedStatus);
  CHECK(s.fifo);
  CHECK(s.priority == 80);
  CHECK(s.memory_locked);
}

TEST_CASE("proc: the calling thread as the kernel sees it") {
  const auto threads = read_threads(::getpid());
  REQUIRE_FALSE(threads.empty());
  const auto self = calling_thread_settings();
  REQUIRE(self);
  int policy = 0;
  sched_param param{};
  pthread_getschedparam(pthread_self(), &policy, &param);
  CHECK(self->fifo == (policy == SCHED_FIFO));
  CHECK_FALSE(self->cpus.empty());
  CHECK(read_threads(-1).empty());
}
