// SPDX-License-Identifier: Apache-2.0
// The flight recorder in the control tick against the emulated hand in lockstep: a dump asked for
// on the socket and one written when a fault latches, each run back through a new core and
// compared bit for bit, and not identical once one recorded input is altered; one when the core
// loses the object. Also the sessions that tests/daemon/data/flight keeps as regression tests of
// the core: SDH_RECORD_FLIGHTS=DIR writes them into DIR (README "Flight recorder", re-recording).
#include "control_rig.hpp"
#include "dump_writer.hpp"
#include "flight_file.hpp"
#include "reply_text.hpp"
#include "temp_dir.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>

using namespace daemon_test;

namespace {

void grasp(ControlRig& rig) {
  REQUIRE(rig.run_until(20.0, [&] { return rig.control->ready(); }));
  REQUIRE(rig.request(Verb::close).ok);
  REQUIRE(rig.run_until(15.0, [&] { return rig.state() == State::grasp; }));
}

bool turns_done(ControlRig& rig, double timeout_s) {
  return rig.run_until(timeout_s, [&] { return rig.control->queued_steps() == 0 && rig.state() == State::grasp; });
}

/// Asks for a dump as the socket thread would and steps until the ring is frozen.
std::uint64_t ask_dump(ControlRig& rig) {
  const std::uint64_t id = ++rig.last_id;
  REQUIRE(rig.queues.requests.try_push(OperatorRequest{id, Verb::dump, 1}));
  REQUIRE(rig.run_until(0.1, [&] { return rig.control->recorder().frozen(); }));
  return id;
}

FlightDump read_back(const std::string& path) {
  std::string error;
  std::optional<FlightDump> dump = read_dump(path, error);
  INFO(error);
  REQUIRE(dump);
  return std::move(*dump);
}

int count_events(const FlightDump& dump, Event event) {
  int n = 0;
  for (const TickRecord& r : dump.records) n += (r.flags & kStepped) && r.out.event == event ? 1 : 0;
  return n;
}

void check_identical(const FlightDump& dump) {
  const ReplayResult r = replay(dump);
  INFO("differs at tick " << r.tick << " (record " << r.record << "): " << r.field << " recorded " << r.recorded
                          << ", replayed " << r.replayed);
  CHECK(r.identical);
  CHECK(r.records == dump.records.size());
}

}  // namespace

TEST_CASE("a dump asked for replays bit for bit, and not once one input in it is altered", "[recorder]") {
  sdh::test::TempDir dir;
  DaemonConfig config;
  config.recorder_seconds = 2.0;  // shorter than the session: it starts from a copy of the core
  ControlRig rig("wood_cylinder", config);
  DumpWriter writer(dir / "flight", 5, rig.config.core, rig.config.loop_rate_hz);
  grasp(rig);
  REQUIRE(rig.request(Verb::ccw, 4).ok);
  REQUIRE(turns_done(rig, 20.0));
  REQUIRE(rig.request(Verb::cw, 2).ok);
  REQUIRE(turns_done(rig, 20.0));

  const std::uint64_t id = ask_dump(rig);
  CHECK(rig.control->recorder().cause() == DumpCause::request);
  const std::optional<DumpResult> written = writer.poll(rig.control->recorder(), 1.7e9);
  REQUIRE(written);
  INFO(written->error);
  REQUIRE(written->ok);
  CHECK(written->request_id == std::optional<std::uint64_t>(id));
  CHECK(DumpWriter::reply(*written).rfind("ok dump " + written->path + " records=", 0) == 0);
  CHECK(rig.control->recorder().recording());

  const FlightDump dump = read_back(written->path);
  // The last 2 s, from the oldest core copy in it: at least two thirds of the ring.
  CHECK(dump.core.has_value());
  CHECK(dump.records.size() >= 134);
  CHECK(dump.records.size() <= 200);
  CHECK(count_events(dump, Event::turn_started) >= 2);
  CHECK(dump.records.back().tick == rig.control->counters().ticks);
  check_identical(dump);
  CHECK(replay(dump).steps == dump.records.size());  // no fault: the core stepped every tick

  // One tactile reading 0.1% off in the middle of a turn: the replay no longer matches from
  // there on, and says where.
  std::size_t altered_at = 0;
  for (std::size_t i = dump.records.size() / 3; i < dump.records.size(); ++i) {
    if (dump.records[i].in.contacts[0].present && dump.records[i].in.tactile_age_s < 0.005) {
      altered_at = i;
      break;
    }
  }
  REQUIRE(altered_at > 0);
  FlightDump altered = dump;
  altered.records[altered_at].in.contacts[0].force_n *= 1.001;
  std::string error;
  REQUIRE(write_dump(dir / "altered.sdhflt", altered, error));
  const ReplayResult r = replay(read_back(dir / "altered.sdhflt"));
  CHECK_FALSE(r.identical);
  CHECK(r.record >= altered_at);
  CHECK(r.tick >= dump.records[altered_at].tick);

  // Recording goes on after the dump, afresh.
  rig.run_for(0.5);
  CHECK(rig.control->recorder().size() >= 49);
  CHECK(rig.control->recorder().record(0).tick > dump.records.back().tick);
}

TEST_CASE("a fault latching writes a dump of the seconds before it, and a dump asked for meanwhile is busy",
          "[recorder]") {
  sdh::test::TempDir dir;
  DaemonConfig config;
  config.recorder_seconds = 3.0;
  ControlRig rig("wood_cylinder", config);
  DumpWriter writer(dir / "flight", 5, rig.config.core, rig.config.loop_rate_hz);
  grasp(rig);
  REQUIRE(rig.request(Verb::ccw, 2).ok);
  REQUIRE(turns_done(rig, 20.0));
  rig.tactile_silent = true;
  REQUIRE(rig.run_until(2.0, [&] { return !rig.control->faults().empty(); }));
  CHECK(rig.control->recorder().frozen());
  CHECK(rig.control->recorder().cause() == DumpCause::fault);
  CHECK_FALSE(rig.control->recorder().request_id());

  const OperatorReply busy = rig.request(Verb::dump);
  CHECK_FALSE(busy.ok);
  CHECK(busy.error == CommandError::busy);
  CHECK(operator_reply(busy).find("writing a dump") != std::string::npos);

  const std::optional<DumpResult> written = writer.poll(rig.control->recorder(), 1.7e9);
  REQUIRE(written);
  REQUIRE(written->ok);
  CHECK(written->path.find("-fault.sdhflt") != std::string::npos);
  const FlightDump dump = read_back(written->path);
  // The tick that latched it is the last one, and the silence before it is in the inputs.
  CHECK(dump.records.back().faults.has(Fault::tactile_stale));
  CHECK(dump.records.back().in.tactile_age_s > rig.config.tactile_stale_s);
  CHECK(dump.records.front().faults.empty());
  check_identical(dump);

  // Held still while faulted: those ticks are recorded, the core does not step in them.
  rig.run_for(1.0);
  REQUIRE(rig.control->recorder().size() >= 99);
  CHECK((rig.control->recorder().record(50).flags & kStepped) == 0);
  CHECK(rig.control->counters().dumps_missed == 0);
}

TEST_CASE("an object lost writes a dump ending at the tick the core said so", "[recorder]") {
  sdh::test::TempDir dir;
  DaemonConfig config;
  config.recorder_seconds = 3.0;
  ControlRig rig("wood_cylinder", config);
  DumpWriter writer(dir / "flight", 5, rig.config.core, rig.config.loop_rate_hz);
  grasp(rig);
  rig.run_for(0.5);
  // The hand opens behind the daemon's back, as fingers pushed open would, whatever the daemon
  // sends: the object falls from the pads, and the core loses it. Slowly (3 °/s: each millisecond
  // the targets a little further out than the fingers are), as a still hand's readings can change:
  // faster, the daemon would not believe them (JointReadingGate) and would latch
  // joint_readings_implausible before it saw the object go.
  const auto keep_open = [&] {
    sim::AxisValues opening = rig.joints.actual_angles_deg();
    for (const int axis : {1, 5}) opening[static_cast<std::size_t>(axis)] -= 0.003;
    for (const int axis : {2, 6}) opening[static_cast<std::size_t>(axis)] -= 0.003;
    rig.joints.set_target_angles_deg(opening);
    rig.joints.start_move();
  };
  const bool frozen = rig.run_until(5.0, [&] {
    keep_open();
    return rig.control->recorder().frozen();
  });
  INFO("state " << to_string(rig.state()) << ", force " << rig.telemetry().grasp_force_n << " N, faults "
                << fault_names(rig.telemetry().faults) << ", dropped " << rig.dropped() << ", lost "
                << rig.count(Event::object_lost) << ", joint readings not believed "
                << rig.control->joint_link().reading_gate().rejected());
  REQUIRE(frozen);
  CHECK(rig.control->recorder().cause() == DumpCause::object_lost);
  const std::optional<DumpResult> written = writer.poll(rig.control->recorder(), 1.7e9);
  REQUIRE(written);
  REQUIRE(written->ok);
  CHECK(written->path.find("-object_lost.sdhflt") != std::string::npos);
  const FlightDump dump = read_back(written->path);
  CHECK(dump.records.back().out.event == Event::object_lost);
  CHECK(count_events(dump, Event::object_lost) == 1);
  check_identical(dump);
}

TEST_CASE("the regression sessions replay bit for bit (SDH_RECORD_FLIGHTS=DIR keeps them)", "[recorder]") {
  sdh::test::TempDir dir;
  const char* keep = std::getenv("SDH_RECORD_FLIGHTS");
  struct Session {
    const char* name;
    const char* scenario;
    double seconds;  ///< the ring: the whole session (from a fresh core) or its last 2 s (from a copy)
    Verb first;
    Verb second;
  };
  for (const Session& s : {Session{"wood_cylinder-fresh-close-ccw-cw", "wood_cylinder", 20.0, Verb::ccw, Verb::cw},
                           Session{"plastic_ellipse-copy-cw-ccw", "plastic_ellipse", 2.0, Verb::cw, Verb::ccw}}) {
    INFO(s.name);
    DaemonConfig config;
    config.recorder_seconds = s.seconds;
    ControlRig rig(s.scenario, config);
    DumpWriter writer(dir / s.name, 1, rig.config.core, rig.config.loop_rate_hz);
    grasp(rig);
    REQUIRE(rig.request(s.first, 3).ok);
    REQUIRE(turns_done(rig, 20.0));
    REQUIRE(rig.request(s.second, 2).ok);
    REQUIRE(turns_done(rig, 20.0));
    ask_dump(rig);
    const std::optional<DumpResult> written = writer.poll(rig.control->recorder(), 1.7e9);
    REQUIRE(written);
    INFO(written->error);
    REQUIRE(written->ok);
    const FlightDump dump = read_back(written->path);
    REQUIRE_FALSE(dump.records.empty());
    const bool fresh = s.seconds > 10.0;
    CHECK(dump.core.has_value() != fresh);
    CHECK(((dump.records.front().flags & kFreshCore) != 0) == fresh);
    if (fresh) CHECK(count_events(dump, Event::grasped) == 1);
    CHECK(count_events(dump, Event::turn_started) + count_events(dump, Event::turn_refused) >= (fresh ? 5 : 3));
    check_identical(dump);
    if (keep) {
      const std::filesystem::path to = std::filesystem::path(keep) / (std::string(s.name) + ".sdhflt");
      std::filesystem::copy_file(written->path, to, std::filesystem::copy_options::overwrite_existing);
      WARN("recorded " << to.string() << ": " << dump.records.size() << " ticks");
    }
  }
}
