// SPDX-License-Identifier: Apache-2.0
#include "stop_signals.hpp"

#include <cerrno>
#include <cmath>
#include <csignal>
#include <ctime>

namespace sdh::client {

namespace {

volatile std::sig_atomic_t g_stop_requested = 0;
extern "C" void request_stop(int) { g_stop_requested = 1; }

}  // namespace

StopSignals::StopSignals() {
  g_stop_requested = 0;
  struct sigaction action {};
  action.sa_handler = request_stop;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &previous_int_);
  sigaction(SIGTERM, &action, &previous_term_);
  sigset_t stop;
  sigemptyset(&stop);
  sigaddset(&stop, SIGINT);
  sigaddset(&stop, SIGTERM);
  sigprocmask(SIG_BLOCK, &stop, &previous_mask_);
  wait_mask_ = previous_mask_;
  sigdelset(&wait_mask_, SIGINT);
  sigdelset(&wait_mask_, SIGTERM);
}

StopSignals::~StopSignals() {
  sigprocmask(SIG_SETMASK, &previous_mask_, nullptr);
  sigaction(SIGINT, &previous_int_, nullptr);
  sigaction(SIGTERM, &previous_term_, nullptr);
}

bool StopSignals::requested() const { return g_stop_requested != 0; }

int StopSignals::wait(pollfd* fds, std::size_t count, double timeout_s) const {
  if (requested()) return 0;
  timespec timeout{};
  if (timeout_s >= 0.0) {
    const double whole_s = std::floor(timeout_s);
    timeout.tv_sec = static_cast<time_t>(whole_s);
    timeout.tv_nsec = static_cast<long>((timeout_s - whole_s) * 1e9);
  }
  const int n = ::ppoll(fds, count, timeout_s >= 0.0 ? &timeout : nullptr, &wait_mask_);
  if (n < 0 && errno == EINTR) return 0;
  return n;
}

}  // namespace sdh::client
