// SPDX-License-Identifier: Apache-2.0
// Child processes with captured output: what they print, how they end, and one that will not.
#include "child_process.hpp"

#include <catch2/catch.hpp>

#include <signal.h>

using namespace sdh::bench;

TEST_CASE("child: standard output and error are captured apart, with the exit status") {
  CapturedChild::Started started = CapturedChild::start({"sh", "-c", "echo out; echo err >&2; exit 3"});
  REQUIRE(started.child);
  const ChildExit exit = started.child->finish(60'000);
  CHECK(exit.exited);
  CHECK(exit.status == 3);
  CHECK_FALSE(exit.timed_out);
  CHECK(exit.describe() == "exit status 3");
  CHECK(started.child->captured_stdout() == "out\n");
  CHECK(started.child->captured_stderr() == "err\n");
}

TEST_CASE("child: a program that is not there is an error naming it") {
  CapturedChild::Started started = CapturedChild::start({"sdh-no-such-program"});
  CHECK_FALSE(started.child);
  CHECK(started.error == "cannot start sdh-no-such-program: posix_spawnp: No such file or directory");
}

TEST_CASE("child: one still running at the deadline is killed, and SIGINT ends one early, even if ignored here") {
  CapturedChild::Started sleeper = CapturedChild::start({"sleep", "600"});
  REQUIRE(sleeper.child);
  CHECK_FALSE(sleeper.child->wait_for_exit(0));
  const ChildExit killed = sleeper.child->finish(50);
  CHECK_FALSE(killed.exited);
  CHECK(killed.timed_out);
  CHECK(killed.signal == SIGKILL);
  CHECK(killed.describe() == "killed by signal 9 (Killed), still running at the deadline");

  // Ignored signals stay ignored across exec unless the child is started with the defaults.
  struct sigaction ignore {};
  struct sigaction previous {};
  ignore.sa_handler = SIG_IGN;
  sigaction(SIGINT, &ignore, &previous);
  CapturedChild::Started interrupted = CapturedChild::start({"sleep", "600"});
  sigaction(SIGINT, &previous, nullptr);
  REQUIRE(interrupted.child);
  interrupted.child->send(SIGINT);
  const ChildExit ended = interrupted.child->finish(60'000);
  CHECK_FALSE(ended.timed_out);
  CHECK(ended.signal == SIGINT);
}
