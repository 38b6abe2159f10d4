// SPDX-License-Identifier: Apache-2.0
#include "cyclictest_side.hpp"

#include "sdh/rt/periodic_loop.hpp"

#include <sched.h>
#include <signal.h>

namespace sdh::bench {

namespace {

/// What cyclictest said on its standard error, on one line.
std::string one_line(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  for (char& c : text) c = c == '\n' ? ' ' : c;
  return text;
}

}  // namespace

CyclictestSide::CyclictestSide(const LoopLatencyOptions& options) : options_(options) {
  CapturedChild::Started started = CapturedChild::start(cyclictest_command(options, rt::LatencyHistogram::kBins));
  if (!started.child) {
    problem_ = started.error + " (cyclictest is in Debian's rt-tests; scripts/install-deps installs it)";
    return;
  }
  child_.emplace(std::move(*started.child));
}

void CyclictestSide::wait_until_measuring(int timeout_ms) {
  if (!child_) return;
  const bool expect_fifo = options_.realtime != rt::RealtimeMode::ignore;
  const std::int64_t deadline_ns = rt::monotonic_ns() + std::int64_t{timeout_ms} * 1'000'000;
  // An exit here (no priority, a bad option) is reported by finish().
  while (!child_->wait_for_exit(0)) {
    const bool late = rt::monotonic_ns() >= deadline_ns;
    for (const ThreadScheduling& thread : read_threads(child_->pid())) {
      if (thread.tid == child_->pid()) continue;  // the main thread only starts and reports
      // Its measuring thread sets its own policy once started; past the deadline, take it as it is.
      if (expect_fifo && thread.policy != SCHED_FIFO && !late) continue;
      settings_ = settings_of(thread, read_status(child_->pid()));
      return;
    }
    if (late) return;
    child_->wait_for_exit(1);  // looks again in a millisecond, or as soon as it ends
  }
}

void CyclictestSide::finish(bool early, int timeout_ms) {
  if (!child_) return;
  if (early) child_->send(SIGINT);
  const ChildExit exit = child_->finish(timeout_ms);
  if (!exit.exited || exit.status != 0) {
    const std::string said = one_line(child_->captured_stderr());
    problem_ = "cyclictest ended with " + exit.describe() + (said.empty() ? "" : ": " + said);
    return;
  }
  CyclictestParse parsed = parse_cyclictest_histogram(child_->captured_stdout());
  if (!parsed.histogram) {
    problem_ = parsed.error;
    return;
  }
  histogram_ = std::move(parsed.histogram);
}

}  // namespace sdh::bench
