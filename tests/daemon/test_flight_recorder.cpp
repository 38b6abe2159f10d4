// SPDX-License-Identifier: Apache-2.0
// The flight recorder on its own: the ring's wrap-around, freezing and checkpoints, the dump
// file's round trip and its refusals, the replay's bit-for-bit comparison, and the writer's file
// names and their bound. The whole daemon against the emulator is in
// test_flight_recorder_lockstep.cpp.
#include "dump_writer.hpp"
#include "flight_file.hpp"
#include "flight_recorder.hpp"
#include "temp_dir.hpp"

#include <catch2/catch.hpp>

#include <algorithm>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <vector>

using namespace sdh;
using namespace sdh::daemon;
using Catch::Detail::Approx;

namespace {

constexpr double kRate_hz = 100.0;

TickRecord numbered(std::uint64_t tick) {
  TickRecord r;
  r.tick = tick;
  r.now_s = static_cast<double>(tick) / kRate_hz;
  return r;
}

/// A session of the core alone: fresh readings at the open pose, a close at the second tick, the
/// fingers never reaching anything. Each tick steps the core and goes into the ring as the
/// control tick records it.
struct CoreSession {
  CoreConfig config{};
  Core core{config};
  std::uint64_t tick = 0;

  Inputs inputs() const {
    Inputs in;
    in.time_s = static_cast<double>(tick) / kRate_hz;
    in.joints = {config.params.open_pose, config.params.open_pose};
    // The fingers follow the targets slowly, so every step computes something new.
    in.joints[0].proximal_rad += 1e-3 * static_cast<double>(tick);
    in.joints[1].proximal_rad += 1e-3 * static_cast<double>(tick);
    in.joints_age_s = 0.005;
    in.tactile_age_s = 0.01;
    in.command = tick == 2 ? Command::close : Command::none;
    return in;
  }

  void run(FlightRecorder& ring, int ticks) {
    for (int i = 0; i < ticks; ++i) {
      ++tick;
      const bool recording = ring.recording();
      TickRecord r = numbered(tick);
      r.in = inputs();
      r.flags = kStepped;
      if (tick == 1) {
        r.flags |= kFreshCore;
        if (core.resume_grasp(r.in, r.held_targets)) r.flags |= kResumed;
      } else if (recording) {
        ring.checkpoint(core);
      }
      r.out = core.step(r.in);
      if (recording) ring.record(r);
    }
  }
};

FlightDump dump_of(const FlightRecorder& ring, const sdh::test::TempDir& dir) {
  std::size_t records = 0;
  std::string error;
  const std::string path = dir / "ring.sdhflt";
  REQUIRE(write_dump(path, ring, CoreConfig{}, kRate_hz, DumpCause::request, 1.7e9, records, error));
  const std::optional<FlightDump> dump = read_dump(path, error);
  INFO(error);
  REQUIRE(dump);
  return *dump;
}

}  // namespace

TEST_CASE("the flight recorder's ring keeps the newest records, oldest first, when it wraps around", "[recorder]") {
  FlightRecorder ring(5);
  CHECK(ring.capacity() == 5);
  for (std::uint64_t t = 1; t <= 3; ++t) ring.record(numbered(t));
  REQUIRE(ring.size() == 3);
  CHECK(ring.record(0).tick == 1);
  CHECK(ring.record(2).tick == 3);
  for (std::uint64_t t = 4; t <= 12; ++t) ring.record(numbered(t));
  REQUIRE(ring.size() == 5);
  for (std::size_t i = 0; i < 5; ++i) CHECK(ring.record(i).tick == 8 + i);
}

TEST_CASE("a frozen ring takes no dump until it is released, and starts afresh then", "[recorder]") {
  FlightRecorder ring(10);
  for (std::uint64_t t = 1; t <= 4; ++t) ring.record(numbered(t));
  CHECK(ring.recording());
  CHECK_FALSE(ring.frozen());
  REQUIRE(ring.freeze(DumpCause::fault, std::nullopt));
  CHECK(ring.frozen());
  CHECK_FALSE(ring.recording());  // the control tick records only while this is true
  CHECK(ring.cause() == DumpCause::fault);
  CHECK_FALSE(ring.request_id());
  // A second cause while frozen is not taken; the first one's ring stays as it was.
  CHECK_FALSE(ring.freeze(DumpCause::request, 7));
  CHECK(ring.missed_dumps() == 1);
  CHECK(ring.cause() == DumpCause::fault);
  CHECK(ring.size() == 4);
  ring.release();
  CHECK(ring.recording());
  CHECK(ring.size() == 0);
  ring.record(numbered(9));
  REQUIRE(ring.size() == 1);
  CHECK(ring.record(0).tick == 9);
  REQUIRE(ring.freeze(DumpCause::request, 7));
  CHECK(ring.request_id() == std::optional<std::uint64_t>(7));
}

TEST_CASE("a replay starts at a fresh core, or at the oldest checkpoint still in the ring", "[recorder]") {
  FlightRecorder ring(30);  // checkpoints every 10 records
  CHECK(ring.checkpoint_interval() == 10);
  CoreSession session;
  session.run(ring, 20);
  std::optional<FlightRecorder::Start> start = ring.replay_start();
  REQUIRE(start);
  CHECK(start->index == 0);  // the fresh core's tick is still in the ring
  CHECK(start->core == nullptr);
  session.run(ring, 40);  // 60 ticks: the ring holds 31–60; copies before 2, 12, …, 52, the last four kept
  REQUIRE(ring.size() == 30);
  start = ring.replay_start();
  REQUIRE(start);
  REQUIRE(start->core != nullptr);
  CHECK(ring.record(start->index).tick == 32);
  CHECK(ring.record(0).tick == 31);
}

TEST_CASE("a dump reads back as written and replays bit for bit, from a fresh core or a checkpoint", "[recorder]") {
  sdh::test::TempDir dir;
  for (const int ticks : {40, 95}) {
    INFO(ticks << " ticks in a ring of 30");
    FlightRecorder ring(30);
    CoreSession session;
    session.run(ring, ticks);
    const FlightDump dump = dump_of(ring, dir);
    const std::optional<FlightRecorder::Start> start = ring.replay_start();
    REQUIRE(start);
    CHECK(dump.header.version == kFlightVersion);
    CHECK(dump.header.cause == static_cast<std::uint32_t>(DumpCause::request));
    CHECK(dump.header.loop_rate_hz == kRate_hz);
    CHECK(dump.header.first_tick == ring.record(start->index).tick);
    CHECK(dump.core.has_value() == (start->core != nullptr));
    REQUIRE(dump.records.size() == ring.size() - start->index);
    for (std::size_t i = 0; i < dump.records.size(); ++i) {
      const TickRecord& a = ring.record(start->index + i);
      const TickRecord& b = dump.records[i];
      CHECK(b.tick == a.tick);
      CHECK(std::memcmp(&b.in, &a.in, sizeof a.in) == 0);
      std::string x, y;
      CHECK(first_difference(a.out, b.out, x, y) == nullptr);
    }
    const ReplayResult r = replay(dump);
    INFO(r.field << " at tick " << r.tick << ": " << r.recorded << " vs " << r.replayed);
    CHECK(r.identical);
    CHECK(r.steps == dump.records.size());
  }
}

TEST_CASE("a replay names the first tick and field that differ when an input or output is altered", "[recorder]") {
  sdh::test::TempDir dir;
  FlightRecorder ring(60);
  CoreSession session;
  session.run(ring, 50);
  const FlightDump recorded = dump_of(ring, dir);
  REQUIRE(replay(recorded).identical);

  FlightDump altered = recorded;
  altered.records[20].in.time_s += 1e-6;  // one tick a microsecond late
  ReplayResult r = replay(altered);
  CHECK_FALSE(r.identical);
  CHECK(r.record >= 20);
  CHECK(r.tick == altered.records[r.record].tick);
  CHECK_FALSE(r.field.empty());

  altered = recorded;
  altered.records[30].out.grasp_force_n = -0.0;  // 0 before: the same number, not the same bits
  REQUIRE(recorded.records[30].out.grasp_force_n == 0.0);
  r = replay(altered);
  CHECK_FALSE(r.identical);
  CHECK(r.record == 30);
  CHECK(r.field == "grasp_force_n");

  // Through the file too: what is written is what is replayed.
  std::string error;
  REQUIRE(write_dump(dir / "altered.sdhflt", altered, error));
  const std::optional<FlightDump> back = read_dump(dir / "altered.sdhflt", error);
  REQUIRE(back);
  CHECK(replay(*back).record == 30);
}

TEST_CASE("outputs are compared bit for bit: NaNs by their bits, -0 apart from 0", "[recorder]") {
  Outputs a, b;
  std::string x, y;
  CHECK(first_difference(a, b, x, y) == nullptr);
  a.orientation_rad = b.orientation_rad = std::numeric_limits<double>::quiet_NaN();
  CHECK(first_difference(a, b, x, y) == nullptr);
  b.planned_friction = FrictionCheck{};
  CHECK(std::string(first_difference(a, b, x, y)) == "planned_friction");
  a.planned_friction = FrictionCheck{};
  a.planned_friction->normal_angle_rad[1] = 1e-300;
  CHECK(std::string(first_difference(a, b, x, y)) == "planned_friction");
  b = a;
  b.contact_points_mm[1].y() = 1.0;
  CHECK(std::string(first_difference(a, b, x, y)) == "contact_points_mm");
  CHECK(x == "0");
  CHECK(y == "1");
}

TEST_CASE("a file that is not a dump of this build is refused, saying why", "[recorder]") {
  sdh::test::TempDir dir;
  FlightRecorder ring(20);
  CoreSession session;
  session.run(ring, 10);
  std::size_t records = 0;
  std::string error;
  const std::string good = dir / "good.sdhflt";
  REQUIRE(write_dump(good, ring, CoreConfig{}, kRate_hz, DumpCause::fault, 0.0, records, error));
  CHECK(records == 10);
  std::ifstream in(good, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto rewrite = [&](const std::string& name, const std::string& content) {
    std::ofstream(dir / name, std::ios::binary) << content;
    error.clear();
    CHECK_FALSE(read_dump(dir / name, error));
    return error;
  };
  CHECK(rewrite("text", "hello").find("not a flight recorder dump") != std::string::npos);
  std::string other = bytes;
  other[8] = 2;  // version 2
  CHECK(rewrite("version", other).find("dump version 2, this build reads version 1") != std::string::npos);
  other = bytes;
  other[32] = static_cast<char>(other[32] + 8);  // sizeof(Outputs) 8 bytes more
  CHECK(rewrite("layout", other).find("Outputs of") != std::string::npos);
  CHECK(error.find("re-record") != std::string::npos);
  CHECK(rewrite("short", bytes.substr(0, bytes.size() - 3)).find("truncated at record 9 of 10") != std::string::npos);
  CHECK(rewrite("long", bytes + "x").find("bytes after the last") != std::string::npos);
  CHECK_FALSE(read_dump(dir / "missing", error));
  CHECK(error.find("No such file") != std::string::npos);
}

TEST_CASE("the dump writer names each file by its time and cause and keeps the newest max_files", "[recorder]") {
  sdh::test::TempDir dir;
  const std::string flights = dir / "flight";  // made by the writer
  DumpWriter writer(flights, 3, CoreConfig{}, kRate_hz);
  FlightRecorder ring(50);
  CoreSession session;
  CHECK_FALSE(writer.poll(ring, 0.0));  // not frozen: nothing to do

  // Frozen before the core ever stepped: nothing to replay from, said so, and recording again.
  REQUIRE(ring.freeze(DumpCause::request, 5));
  std::optional<DumpResult> result = writer.poll(ring, 0.0);
  REQUIRE(result);
  CHECK_FALSE(result->ok);
  CHECK(result->request_id == std::optional<std::uint64_t>(5));
  CHECK(DumpWriter::reply(*result).rfind("err 11 dump not written: ", 0) == 0);
  CHECK(ring.recording());

  session.run(ring, 20);
  REQUIRE(ring.freeze(DumpCause::fault, std::nullopt));
  result = writer.poll(ring, 1766394011.25);  // 2025-12-22 09:00:11.25 UTC
  REQUIRE(result);
  INFO(result->error);
  REQUIRE(result->ok);
  CHECK(result->path == flights + "/flight-20251222T090011.250Z-fault.sdhflt");
  CHECK(result->records == 20);
  CHECK(result->seconds == Approx(0.2));
  CHECK(ring.recording());
  CHECK(ring.size() == 0);
  CHECK(DumpWriter::reply(*result) == "ok dump " + result->path + " records=20 seconds=0.20\n");
  CHECK(DumpWriter::journal_line(*result).find("dump on fault written to " + result->path) != std::string::npos);
  std::string error;
  const std::optional<FlightDump> dump = read_dump(result->path, error);
  REQUIRE(dump);
  CHECK(replay(*dump).identical);

  // One more each second: the oldest go, the newest three stay; other files are left alone.
  std::ofstream(flights + "/notes.txt") << "kept";
  for (int i = 1; i <= 4; ++i) {
    session.run(ring, 5);
    REQUIRE(ring.freeze(i % 2 ? DumpCause::object_lost : DumpCause::request, std::nullopt));
    result = writer.poll(ring, 1766394011.25 + i);
    REQUIRE(result);
    REQUIRE(result->ok);
  }
  CHECK(result->removed == 1);
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(flights)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  CHECK(names == std::vector<std::string>{"flight-20251222T090013.250Z-request.sdhflt",
                                          "flight-20251222T090014.250Z-object_lost.sdhflt",
                                          "flight-20251222T090015.250Z-request.sdhflt", "notes.txt"});
}
