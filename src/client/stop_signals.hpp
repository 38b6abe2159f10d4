// SPDX-License-Identifier: Apache-2.0
#pragma once
// SIGINT and SIGTERM as a request to stop, for the client's loops that wait on sockets (watch,
// record, the interactive view). The signals stay blocked except inside wait(), which unblocks
// them atomically (ppoll), so a signal that arrives just before the wait still ends it at once
// instead of being noticed only when the daemon next sends something.

#include <poll.h>
#include <signal.h>

#include <cstddef>

namespace sdh::client {

class StopSignals {
 public:
  /// Installs the handlers and blocks the signals; the destructor restores both.
  StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  ~StopSignals();

  bool requested() const;
  /// poll() on `fds` for at most `timeout_s` (negative: no limit), returning early on a stop
  /// request. Returns poll's count, 0 on timeout or a stop request, -1 on another error.
  int wait(pollfd* fds, std::size_t count, double timeout_s) const;

 private:
  sigset_t previous_mask_{};
  sigset_t wait_mask_{};  ///< the previous mask without the stop signals: in force inside wait()
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
};

}  // namespace sdh::client
