// SPDX-License-Identifier: Apache-2.0
// ServiceNotifier against a socket that plays systemd's end, in this process: what each call
// sends, what the watchdog request is made of, and the "not under systemd" answers.
#include "service_notifier.hpp"

#include "notify_listener.hpp"
#include "scoped_env.hpp"
#include "temp_dir.hpp"

#include <catch2/catch.hpp>

#include <unistd.h>

using namespace sdh::daemon;
using namespace sdh::test;
using Catch::Detail::Approx;

namespace {

/// Generous: the message is on the socket before sd_notify returns, this only bounds a failure.
constexpr double kReceiveTimeout_s = 10.0;

void clear_systemd_environment(ScopedEnv& env) {
  env.unset("NOTIFY_SOCKET").unset("WATCHDOG_USEC").unset("WATCHDOG_PID");
}

}  // namespace

TEST_CASE("outside systemd every notification is a no-op that says so", "[service_notifier]") {
  ScopedEnv env;
  clear_systemd_environment(env);
  env.set("WATCHDOG_USEC", "2000000");  // a watchdog without a notify socket is no watchdog
  ServiceNotifier notifier;
  CHECK_FALSE(notifier.under_systemd());
  CHECK(notifier.describe() == "not under systemd (NOTIFY_SOCKET is not set)");
  CHECK_FALSE(notifier.watchdog().enabled);
  CHECK(notifier.watchdog().reason == "not under systemd (NOTIFY_SOCKET is not set)");
  for (const NotifyResult& r :
       {notifier.ready("up"), notifier.status("fine"), notifier.watchdog_ping(), notifier.stopping("bye")}) {
    CHECK(r.outcome == NotifyOutcome::not_under_systemd);
    CHECK(r.error == "not under systemd (NOTIFY_SOCKET is not set)");
  }
  CHECK(notifier.sent() == 0);
  CHECK(notifier.failed() == 0);
}

TEST_CASE("under systemd each call sends its assignments, from this process", "[service_notifier]") {
  TempDir dir;
  NotifyListener systemd(dir / "notify");
  ScopedEnv env;
  clear_systemd_environment(env);
  env.set("NOTIFY_SOCKET", systemd.path())
      .set("WATCHDOG_USEC", "3000000")
      .set("WATCHDOG_PID", std::to_string(::getpid()));
  ServiceNotifier notifier;
  REQUIRE(notifier.under_systemd());
  REQUIRE(notifier.watchdog().enabled);
  CHECK(notifier.watchdog().timeout_s == Approx(3.0));
  CHECK(notifier.watchdog().ping_interval_s == Approx(1.5));
  CHECK(notifier.describe() == "notifying systemd on " + systemd.path() + "; watchdog every 1.5 s (WatchdogSec=3 s)");

  struct Case {
    NotifyResult result;
    const char* expected;
  };
  const Case cases[] = {
      {notifier.ready("running at 100 Hz"), "READY=1\nSTATUS=running at 100 Hz"},
      {notifier.status("joint link up"), "STATUS=joint link up"},
      {notifier.watchdog_ping(), "WATCHDOG=1"},
      {notifier.stopping("stopping: SIGTERM"), "STOPPING=1\nSTATUS=stopping: SIGTERM"},
  };
  for (const Case& c : cases) {
    CHECK(c.result.outcome == NotifyOutcome::sent);
    CHECK(c.result.error.empty());
    const std::optional<NotifyMessage> m = systemd.receive(kReceiveTimeout_s);
    REQUIRE(m);
    CHECK(m->text == c.expected);
    CHECK(m->pid == ::getpid());
    CHECK(m->uid == ::geteuid());
  }
  CHECK(notifier.sent() == 4);
  CHECK(notifier.failed() == 0);
}

TEST_CASE("a STATUS= text with a newline is refused, counted, and sends nothing", "[service_notifier]") {
  TempDir dir;
  NotifyListener systemd(dir / "notify");
  ScopedEnv env;
  clear_systemd_environment(env);
  env.set("NOTIFY_SOCKET", systemd.path());
  ServiceNotifier notifier;
  const NotifyResult r = notifier.ready("up\nMAINPID=1");
  CHECK(r.outcome == NotifyOutcome::failed);
  CHECK(r.error == "STATUS= text must be one line, got 'up\nMAINPID=1'");
  CHECK(notifier.failed() == 1);
  // The next message on the socket is the next good one: nothing was sent in between.
  REQUIRE(notifier.status("up").outcome == NotifyOutcome::sent);
  const std::optional<NotifyMessage> m = systemd.receive(kReceiveTimeout_s);
  REQUIRE(m);
  CHECK(m->text == "STATUS=up");
  CHECK(notifier.sent() == 1);
}

TEST_CASE("a notify socket nobody listens on is a failure naming it", "[service_notifier]") {
  TempDir dir;
  ScopedEnv env;
  clear_systemd_environment(env);
  env.set("NOTIFY_SOCKET", dir / "nobody-here");
  ServiceNotifier notifier;
  const NotifyResult r = notifier.watchdog_ping();
  CHECK(r.outcome == NotifyOutcome::failed);
  CHECK(r.error == "cannot notify systemd on " + (dir / "nobody-here") + " (WATCHDOG=1): No such file or directory");
  CHECK(notifier.failed() == 1);
  CHECK(notifier.sent() == 0);
}

TEST_CASE("why the watchdog is off is said in words", "[service_notifier]") {
  TempDir dir;
  NotifyListener systemd(dir / "notify");
  ScopedEnv env;
  clear_systemd_environment(env);
  env.set("NOTIFY_SOCKET", systemd.path());

  SECTION("the unit sets no WatchdogSec=") {
    const ServiceNotifier notifier;
    CHECK_FALSE(notifier.watchdog().enabled);
    CHECK(notifier.watchdog().reason == "the unit sets no WatchdogSec=");
    CHECK(notifier.describe() ==
          "notifying systemd on " + systemd.path() + "; no watchdog: the unit sets no WatchdogSec=");
  }
  SECTION("the watchdog is meant for another process") {
    const std::string parent = std::to_string(::getppid());
    env.set("WATCHDOG_USEC", "2000000").set("WATCHDOG_PID", parent);
    const ServiceNotifier notifier;
    CHECK_FALSE(notifier.watchdog().enabled);
    CHECK(notifier.watchdog().reason ==
          "WATCHDOG_PID=" + parent + " is another process (this is " + std::to_string(::getpid()) + ")");
  }
  SECTION("WATCHDOG_USEC is not a number") {
    env.set("WATCHDOG_USEC", "soon");
    const ServiceNotifier notifier;
    CHECK_FALSE(notifier.watchdog().enabled);
    CHECK_THAT(notifier.watchdog().reason, Catch::StartsWith("WATCHDOG_USEC='soon' WATCHDOG_PID='' are not valid: "));
  }
  SECTION("without WATCHDOG_PID the watchdog is this process's") {
    env.set("WATCHDOG_USEC", "500000");
    const ServiceNotifier notifier;
    CHECK(notifier.watchdog().enabled);
    CHECK(notifier.watchdog().ping_interval_s == Approx(0.25));
  }
}
