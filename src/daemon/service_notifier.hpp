// SPDX-License-Identifier: Apache-2.0
#pragma once
// Telling systemd how the daemon is doing (sd_notify): READY=1 once it serves, STATUS= lines for
// `systemctl status`, STOPPING=1 when it shuts down, WATCHDOG=1 keep-alives. Outside systemd
// (NOTIFY_SOCKET unset: a developer's shell, the tests) every call is a no-op that says so, so
// the daemon calls them unconditionally.
//
// How the daemon uses it, from its main or housekeeping thread (never the real-time thread: each
// message is a system call on a fresh socket, and the text is built on the heap):
//   ServiceNotifier notifier;                         // at start, reads the environment once
//   journal_log(LogPriority::info, notifier.describe());  // under systemd or not, watchdog or not
//   ... open the command socket, start the control thread ...
//   notifier.ready("running at 100 Hz; joint link bring-up");
//   ... notifier.status("joint link up, tactile link up")   on changes, not per tick
//   ... WATCHDOG=1 as WatchdogGate decides (watchdog_gate.hpp), when watchdog().enabled
//   notifier.stopping("stopping: SIGTERM");           // first thing on shutdown
// STATUS= texts are one line each; READY=1 says the daemon accepts commands, not that the hand
// is up (commands before the hand's bring-up get `err 8 not_ready`).

#include <atomic>
#include <cstdint>
#include <string>
#include <string_view>

namespace sdh::daemon {

enum class NotifyOutcome : std::uint8_t {
  sent,
  not_under_systemd,  ///< NOTIFY_SOCKET is not set: nothing was sent, and nothing needed to be
  failed,             ///< refused here (a bad STATUS= text) or by the socket; see `error`
};

struct NotifyResult {
  NotifyOutcome outcome = NotifyOutcome::sent;
  std::string error;  ///< what went wrong, or why nothing was sent; empty when sent
};

/// What systemd asked of the watchdog (WatchdogSec= of the unit, through WATCHDOG_USEC and
/// WATCHDOG_PID).
struct WatchdogRequest {
  bool enabled = false;
  double timeout_s = 0.0;        ///< systemd kills the daemon after this long without a ping
  double ping_interval_s = 0.0;  ///< half of timeout_s: ping at least this often
  std::string reason;            ///< why it is off (not under systemd, no WatchdogSec=, ...)
};

class ServiceNotifier {
 public:
  /// Reads NOTIFY_SOCKET, WATCHDOG_USEC and WATCHDOG_PID, and leaves them set.
  ServiceNotifier();

  bool under_systemd() const { return !socket_.empty(); }
  /// One line for the start-up log: "notifying systemd on /run/systemd/notify; watchdog every
  /// 1 s (WatchdogSec=2 s)", or "not under systemd (NOTIFY_SOCKET is not set)".
  std::string describe() const;
  const WatchdogRequest& watchdog() const { return watchdog_; }

  /// READY=1 with the status text beside it in the same message.
  NotifyResult ready(std::string_view status);
  /// STATUS=text, shown by `systemctl status`.
  NotifyResult status(std::string_view status);
  /// STOPPING=1 with the status text: systemd then waits for the exit instead of a watchdog.
  NotifyResult stopping(std::string_view status);
  /// WATCHDOG=1.
  NotifyResult watchdog_ping();

  std::uint64_t sent() const { return sent_.load(std::memory_order_relaxed); }
  /// Messages refused or not delivered (a STATUS= text with a newline, a socket error).
  std::uint64_t failed() const { return failed_.load(std::memory_order_relaxed); }

 private:
  NotifyResult send(std::string_view assignments);
  NotifyResult send_with_status(std::string_view assignment, std::string_view status);

  std::string socket_;
  WatchdogRequest watchdog_;
  std::atomic<std::uint64_t> sent_{0};
  std::atomic<std::uint64_t> failed_{0};
};

}  // namespace sdh::daemon
