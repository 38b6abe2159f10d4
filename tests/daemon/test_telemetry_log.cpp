// SPDX-License-Identifier: Apache-2.0
// TelemetryLog: what the journal gets from the control thread's telemetry, by kind (and so by
// MESSAGE_ID): both links coming up, lost and staying silent, faults latched and cleared, and
// the core's events.
#include "journal_log.hpp"
#include "message_ids.hpp"
#include "telemetry_log.hpp"

#include <catch2/catch.hpp>

#include <cerrno>
#include <string>
#include <vector>

using namespace sdh;
using namespace sdh::daemon;

namespace {

struct Entry {
  LogEvent event;
  std::string message;
  std::vector<std::pair<std::string, std::string>> fields;
};

/// Every entry logged while it lives, by kind.
class Captured {
 public:
  Captured() {
    set_log_observer([this](const LoggedEntry& e) {
      const std::optional<LogEvent> kind = event_of(e.message_id);
      REQUIRE(kind);
      CHECK(e.priority == priority(*kind));
      Entry entry{*kind, std::string(e.message), {}};
      for (const LogField& f : e.fields) entry.fields.emplace_back(f.key, f.value);
      entries.push_back(std::move(entry));
    });
  }
  ~Captured() { set_log_observer({}); }
  Captured(const Captured&) = delete;
  Captured& operator=(const Captured&) = delete;

  std::vector<LogEvent> events() const {
    std::vector<LogEvent> out;
    for (const Entry& e : entries) out.push_back(e.event);
    return out;
  }
  std::vector<Entry> entries;

 private:
  static std::optional<LogEvent> event_of(std::string_view id) {
    for (const LogEventInfo& e : kLogEvents) {
      if (e.message_id == id) return e.event;
    }
    return std::nullopt;
  }
};

Telemetry record(double time_s, LinkPhase joints, LinkPhase tactile) {
  Telemetry t;
  t.time_s = time_s;
  t.joint_link = joints;
  t.tactile_link = tactile;
  return t;
}

}  // namespace

TEST_CASE("the joint link's up, lost, silent and up again are each an entry of their kind") {
  Captured log;
  TelemetryLog telemetry("vcan0 0x42/0x43", "vcan0 0x70", 15.0);
  telemetry.update(record(0.0, LinkPhase::bringup, LinkPhase::up));
  CHECK(log.events() == std::vector{LogEvent::tactile_link_up});
  telemetry.update(record(1.0, LinkPhase::up, LinkPhase::up));
  CHECK(log.events() == std::vector{LogEvent::tactile_link_up, LogEvent::joint_link_up});
  CHECK(log.entries.back().message == "joint link up: the joint controller on vcan0 0x42/0x43 answers");
  log.entries.clear();

  Telemetry down = record(2.0, LinkPhase::down, LinkPhase::up);
  down.joint_link_errno = ENODEV;
  telemetry.update(down);
  REQUIRE(log.events() == std::vector{LogEvent::joint_link_lost});
  CHECK(log.entries[0].message.starts_with(
      "joint link lost: the joint controller on vcan0 0x42/0x43 is not connected ("));
  telemetry.update(record(10.0, LinkPhase::bringup, LinkPhase::up));
  CHECK(log.events().size() == 1);  // one loss, one entry
  telemetry.update(record(17.5, LinkPhase::bringup, LinkPhase::up));
  CHECK(log.events() == std::vector{LogEvent::joint_link_lost, LogEvent::joint_link_silent});
  CHECK(log.entries.back().message.find("does not answer; still trying") != std::string::npos);
  telemetry.update(record(30.0, LinkPhase::bringup, LinkPhase::up));
  CHECK(log.events().size() == 2);  // silent said once
  telemetry.update(record(31.0, LinkPhase::up, LinkPhase::up));
  CHECK(log.events() == std::vector{LogEvent::joint_link_lost, LogEvent::joint_link_silent, LogEvent::joint_link_up});
  CHECK(log.entries.back().message == "the joint controller on vcan0 0x42/0x43 answers again");
}

TEST_CASE("the tactile link's up, stale and up again are each an entry of their kind") {
  Captured log;
  TelemetryLog telemetry("vcan0 0x42/0x43", "/dev/ttyUSB0", 15.0);
  telemetry.update(record(0.0, LinkPhase::up, LinkPhase::up));
  CHECK(log.events() == std::vector{LogEvent::joint_link_up, LogEvent::tactile_link_up});
  log.entries.clear();

  // Stale: tactile_stale latched in the record whose tactile link is no longer up.
  Telemetry stale = record(1.0, LinkPhase::up, LinkPhase::bringup);
  stale.faults.add(Fault::tactile_stale);
  telemetry.update(stale);
  REQUIRE(log.events() == std::vector{LogEvent::tactile_link_lost, LogEvent::fault_latched});
  CHECK(log.entries[0].message ==
        "tactile link lost: the tactile controller on /dev/ttyUSB0 does not answer; trying again");
  CHECK(log.entries[1].fields ==
        std::vector<std::pair<std::string, std::string>>{{"FAULT", "tactile_stale"}, {"FAULT_CODE", "2"}});
  Telemetry back = record(3.0, LinkPhase::up, LinkPhase::up);
  back.faults.add(Fault::tactile_stale);
  telemetry.update(back);
  telemetry.update(record(4.0, LinkPhase::up, LinkPhase::up));
  CHECK(log.events() == std::vector{LogEvent::tactile_link_lost, LogEvent::fault_latched, LogEvent::tactile_link_up,
                                    LogEvent::fault_cleared});
}

TEST_CASE("a link that never comes up is said once, as silent, not as lost") {
  Captured log;
  TelemetryLog telemetry("vcan0 0x42/0x43", "vcan0 0x70", 15.0);
  for (double t = 0.0; t < 40.0; t += 1.0) telemetry.update(record(t, LinkPhase::down, LinkPhase::down));
  CHECK(log.events() == std::vector{LogEvent::joint_link_silent, LogEvent::tactile_link_silent});
}

TEST_CASE("the core's events are entries of their own kinds, with EVENT=") {
  Captured log;
  TelemetryLog telemetry("j", "t", 15.0);
  telemetry.update(record(0.0, LinkPhase::up, LinkPhase::up));
  log.entries.clear();
  const std::vector<std::pair<Event, LogEvent>> kinds{{Event::grasped, LogEvent::grasped},
                                                      {Event::nothing_grasped, LogEvent::nothing_grasped},
                                                      {Event::close_timeout, LogEvent::close_timeout},
                                                      {Event::object_lost, LogEvent::object_lost},
                                                      {Event::opened, LogEvent::opened},
                                                      {Event::move_timeout, LogEvent::move_timeout},
                                                      {Event::turn_refused, LogEvent::turn_refused},
                                                      {Event::slip, LogEvent::slip}};
  for (const auto& [event, kind] : kinds) {
    Telemetry t = record(1.0, LinkPhase::up, LinkPhase::up);
    t.event = event;
    telemetry.update(t);
    REQUIRE(!log.entries.empty());
    CHECK(log.entries.back().event == kind);
    CHECK(log.entries.back().fields.front() == std::pair<std::string, std::string>{"EVENT", to_string(event)});
  }
  CHECK(log.entries.size() == kinds.size());
}
