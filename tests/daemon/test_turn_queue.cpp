// SPDX-License-Identifier: Apache-2.0
// The turn steps waiting for the core: order, bound, cancel.
#include "turn_queue.hpp"

#include <catch2/catch.hpp>

using namespace sdh;
using namespace sdh::daemon;

TEST_CASE("turn steps come out in the order they were asked for") {
  TurnQueue q(50);
  REQUIRE(q.push(Command::turn_cw, 2));
  REQUIRE(q.push(Command::turn_ccw, 1));
  REQUIRE(q.push(Command::turn_ccw, 1));
  REQUIRE(q.push(Command::turn_cw, 1));
  CHECK(q.steps() == 5);
  const Command expected[] = {Command::turn_cw, Command::turn_cw, Command::turn_ccw, Command::turn_ccw,
                              Command::turn_cw};
  for (const Command c : expected) {
    const auto next = q.pop();
    REQUIRE(next);
    CHECK(*next == c);
  }
  CHECK_FALSE(q.pop());
  CHECK(q.steps() == 0);
}

TEST_CASE("a burst beyond the bound is refused whole") {
  TurnQueue q(10);
  REQUIRE(q.push(Command::turn_cw, 7));
  CHECK_FALSE(q.push(Command::turn_ccw, 4));
  CHECK(q.steps() == 7);
  CHECK(q.push(Command::turn_ccw, 3));
  CHECK(q.steps() == 10);
  CHECK_FALSE(q.push(Command::turn_cw, 1));
}

TEST_CASE("turn queue refuses what is not a turn") {
  TurnQueue q(10);
  CHECK_FALSE(q.push(Command::close, 1));
  CHECK_FALSE(q.push(Command::turn_cw, 0));
  CHECK_FALSE(q.push(Command::turn_cw, -3));
  CHECK(q.steps() == 0);
}

TEST_CASE("alternating single steps fill the bound without running out of runs") {
  TurnQueue q(kMaxQueuedStepsLimit);
  for (int i = 0; i < kMaxQueuedStepsLimit; ++i) REQUIRE(q.push(i % 2 ? Command::turn_ccw : Command::turn_cw, 1));
  CHECK_FALSE(q.push(Command::turn_cw, 1));
  for (int i = 0; i < kMaxQueuedStepsLimit; ++i) {
    const auto next = q.pop();
    REQUIRE(next);
    CHECK(*next == (i % 2 ? Command::turn_ccw : Command::turn_cw));
  }
}

TEST_CASE("cancel drops every waiting step and says how many") {
  TurnQueue q(20);
  q.push(Command::turn_cw, 4);
  q.push(Command::turn_ccw, 3);
  q.pop();
  CHECK(q.cancel() == 6);
  CHECK(q.steps() == 0);
  CHECK_FALSE(q.pop());
  CHECK(q.push(Command::turn_ccw, 20));
}
