// SPDX-License-Identifier: Apache-2.0
// The test plays systemd for notifier_probe (the notifier and the watchdog gate wired as the
// daemon wires them): a notify socket named in NOTIFY_SOCKET, WATCHDOG_USEC and WATCHDOG_PID set
// as for a unit with WatchdogSec=. While the probe's heartbeat advances WATCHDOG=1 keeps coming;
// once it has stalled and the probe has said so, none comes; when it advances again the pings
// resume. Every message must come from the probe's own pid, as NotifyAccess=main demands.
#include "child_process.hpp"
#include "notify_listener.hpp"
#include "temp_dir.hpp"

#include <catch2/catch.hpp>

#include <chrono>

using namespace sdh::test;

namespace {

constexpr double kWatchdog_s = 0.2;  // WatchdogSec=: pings every 0.1 s, checks every 0.05 s
/// Deadline for anything that must come: generous, so that a loaded machine only makes it slow.
constexpr double kDeadline_s = 20.0;

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

/// Receives until a message satisfies `wanted` (returned) or the deadline passes (none); counts
/// the WATCHDOG=1 pings seen on the way in `pings`.
template <class Wanted>
std::optional<NotifyMessage> receive_until(NotifyListener& systemd, pid_t probe, Wanted wanted, int& pings) {
  const double deadline = now_s() + kDeadline_s;
  while (now_s() < deadline) {
    std::optional<NotifyMessage> m = systemd.receive(deadline - now_s());
    if (!m) break;
    INFO("message '" << m->text << "' from pid " << m->pid);
    CHECK(m->pid == probe);
    if (m->has("WATCHDOG=1")) ++pings;
    if (wanted(*m)) return m;
  }
  return std::nullopt;
}

}  // namespace

TEST_CASE("WATCHDOG=1 comes while the heartbeat advances and stops when it stalls", "[watchdog][systemd]") {
  TempDir dir;
  NotifyListener systemd(dir / "notify");
  ChildOptions options;
  options.set_env = {"NOTIFY_SOCKET=" + systemd.path(),
                     "WATCHDOG_USEC=" + std::to_string(static_cast<int>(kWatchdog_s * 1e6))};
  options.unset_env = {"LISTEN_FDS", "LISTEN_PID"};
  options.watchdog_pid_is_child = true;
  options.stdout_path = dir / "probe.out";
  options.stderr_path = dir / "probe.err";
  ChildProcess probe({SDH_NOTIFIER_PROBE}, options);
  const auto probe_said = [&] { return read_file(options.stdout_path) + read_file(options.stderr_path); };

  int pings = 0;
  const auto ready = receive_until(
      systemd, probe.pid(), [](const NotifyMessage& m) { return m.has("READY=1"); }, pings);
  if (!ready) FAIL("no READY=1; the probe said: " << probe_said());
  CHECK(ready->value("STATUS") == "heartbeat advancing");

  // Advancing: pings keep coming.
  pings = 0;
  const auto third_ping = receive_until(
      systemd, probe.pid(), [&](const NotifyMessage&) { return pings >= 3; }, pings);
  if (!third_ping) FAIL("fewer than 3 pings while the heartbeat advanced; the probe said: " << probe_said());

  // Stalled: the probe says it withholds the watchdog, and from then on no ping comes.
  probe.send_line("stall");
  const auto withheld = receive_until(
      systemd, probe.pid(), [](const NotifyMessage& m) { return m.value("STATUS").ends_with("watchdog withheld"); },
      pings);
  if (!withheld) FAIL("the probe never said it withheld the watchdog; it said: " << probe_said());
  CHECK(withheld->value("STATUS").starts_with("control loop heartbeat frozen at "));
  // Ten watchdog intervals, twenty ping intervals: a gate that ignored the heartbeat would have
  // pinged about twenty times.
  int pings_after_stall = 0;
  const double quiet_until = now_s() + 10 * kWatchdog_s;
  while (now_s() < quiet_until) {
    const std::optional<NotifyMessage> m = systemd.receive(quiet_until - now_s());
    if (!m) break;
    INFO("after the stall: '" << m->text << "'");
    CHECK(m->pid == probe.pid());
    if (m->has("WATCHDOG=1")) ++pings_after_stall;
  }
  CHECK(pings_after_stall == 0);

  // Advancing again: the pings resume.
  probe.send_line("advance");
  pings = 0;
  if (!receive_until(
          systemd, probe.pid(), [&](const NotifyMessage&) { return pings >= 1; }, pings)) {
    FAIL("no ping after the heartbeat advanced again; the probe said: " << probe_said());
  }

  probe.send_line("stop");
  const auto stopping = receive_until(
      systemd, probe.pid(), [](const NotifyMessage& m) { return m.has("STOPPING=1"); }, pings);
  if (!stopping) FAIL("no STOPPING=1; the probe said: " << probe_said());
  CHECK(probe.wait_exit(kDeadline_s) == 0);
  CHECK_THAT(read_file(options.stdout_path), Catch::StartsWith("notifying systemd on " + systemd.path() +
                                                               "; watchdog every 0.1 s (WatchdogSec=0.2 s)"));
}

TEST_CASE("a watchdog meant for another process is no watchdog", "[watchdog][systemd]") {
  TempDir dir;
  NotifyListener systemd(dir / "notify");
  ChildOptions options;
  options.set_env = {"NOTIFY_SOCKET=" + systemd.path(), "WATCHDOG_USEC=200000", "WATCHDOG_PID=1"};
  options.stdout_path = dir / "probe.out";
  options.stderr_path = dir / "probe.err";
  ChildProcess probe({SDH_NOTIFIER_PROBE}, options);
  CHECK(probe.wait_exit(kDeadline_s) == 2);
  CHECK_THAT(read_file(options.stderr_path), Catch::Contains("needs a watchdog: WATCHDOG_PID=1 is another process"));
}
