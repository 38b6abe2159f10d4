// SPDX-License-Identifier: Apache-2.0
// The control tick allocates nothing on the heap, nor does the links' service between ticks: over
// a whole session against the emulated hand (bring-up, close, turns both ways, a fault and its
// clearing, tactile frames not believed, open), counted around each tick and each service only,
// since the emulator and the test's own bookkeeping may allocate. The flight recorder records
// every tick, freezes its ring for a fault and a `dump`, and records again once the writer (the
// socket thread's, here between ticks) has written it.
#include "allocation_counter.hpp"
#include "control_rig.hpp"
#include "dump_writer.hpp"
#include "temp_dir.hpp"

#include <catch2/catch.hpp>

using namespace daemon_test;

TEST_CASE("the control tick makes no heap allocation over a whole session") {
  ControlRig rig("wood_cylinder");
  sdh::test::TempDir dir;
  DumpWriter writer(dir / "flight", 10, rig.config.core, rig.config.loop_rate_hz);
  std::size_t allocations = 0;
  int ticks = 0;
  int dumps = 0;
  rig.before_tick = [] { sdh::test::start_counting_allocations(); };
  rig.after_tick = [&] {
    allocations += sdh::test::stop_counting_allocations();
    ++ticks;
    if (const auto written = writer.poll(rig.control->recorder(), 1.7e9)) dumps += written->ok ? 1 : 0;
  };
  int services = 0;
  rig.before_service = [] { sdh::test::start_counting_allocations(); };
  rig.after_service = [&] {
    allocations += sdh::test::stop_counting_allocations();
    ++services;
  };
  REQUIRE(rig.run_until(20.0, [&] { return rig.control->ready(); }));
  REQUIRE(rig.request(Verb::close).ok);
  REQUIRE(rig.run_until(15.0, [&] { return rig.state() == State::grasp; }));
  REQUIRE(rig.request(Verb::ccw, 4).ok);
  rig.run_for(3.0);
  REQUIRE(rig.request(Verb::cw, 4).ok);
  rig.run_for(1.0);
  REQUIRE(rig.queues.requests.try_push(OperatorRequest{++rig.last_id, Verb::dump, 1}));
  rig.run_for(2.0);
  CHECK(dumps == 1);
  rig.tactile_silent = true;
  REQUIRE(rig.run_until(2.0, [&] { return !rig.control->faults().empty(); }));
  CHECK_FALSE(rig.request(Verb::clear).ok);
  // Frames the frame gate does not believe, and one it skips as sent again.
  const std::uint32_t stamp_ms = rig.control->tactile_link().client().latest_frame()->timestamp_ms;
  for (const std::uint32_t stamp : {stamp_ms - 1000, stamp_ms - 967, stamp_ms}) {
    rig.send_tactile_frame(stamp);
    rig.run_for(0.05);
  }
  CHECK(rig.control->tactile_link().frame_gate().rejected() == 2);
  CHECK(rig.control->tactile_link().frame_gate().repeated() == 1);
  rig.tactile_silent = false;
  rig.run_for(1.0);
  CHECK(rig.request(Verb::clear).ok);
  REQUIRE(rig.request(Verb::stop).ok);
  REQUIRE(rig.request(Verb::open).ok);
  rig.run_for(3.0);
  CHECK(ticks > 1000);         // about 15 s at 100 Hz
  CHECK(services > 9 * 1000);  // and the joint link's service between ticks, every millisecond
  CHECK(dumps == 2);           // the request's and the fault's
  CHECK(rig.control->recorder().size() > 300);
  CHECK(allocations == 0);
}
