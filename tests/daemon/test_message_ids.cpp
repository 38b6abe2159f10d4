// SPDX-License-Identifier: Apache-2.0
// The journal's event kinds (message_ids.hpp): each its own well-formed MESSAGE_ID, the shipped
// catalog (systemd/sdh-teleop.catalog) with an entry for each and no other, and priorities that
// follow the policy of journal_log.hpp. journal-catalog checks the catalog as journalctl reads it.
#include "journal_log.hpp"
#include "message_ids.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <set>
#include <string>

using namespace sdh::daemon;

namespace {

bool is_id128(std::string_view id) {
  if (id.size() != 32 || id == std::string(32, '0')) return false;
  for (const char c : id) {
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  }
  return true;
}

/// The IDs of the catalog's entries: the lines "-- ID".
std::multiset<std::string> catalog_ids() {
  std::ifstream in(SDH_SYSTEMD_UNIT_DIR "/sdh-teleop.catalog");
  REQUIRE(in);
  std::multiset<std::string> ids;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("-- ", 0) == 0) ids.insert(line.substr(3));
  }
  return ids;
}

}  // namespace

TEST_CASE("every event kind has its own MESSAGE_ID and name") {
  std::set<std::string_view> ids, names;
  for (const LogEventInfo& e : kLogEvents) {
    INFO(e.name);
    CHECK(is_id128(e.message_id));
    CHECK(ids.insert(e.message_id).second);
    CHECK(names.insert(e.name).second);
    CHECK(log_event_named(e.name) == e.event);
    CHECK(message_id(e.event) == e.message_id);
  }
  CHECK(ids.size() == kLogEventCount);
  CHECK_FALSE(log_event_named("no_such_kind"));
}

TEST_CASE("the catalog has one entry per MESSAGE_ID and no other") {
  const std::multiset<std::string> in_catalog = catalog_ids();
  std::multiset<std::string> in_header;
  for (const LogEventInfo& e : kLogEvents) in_header.insert(std::string(e.message_id));
  CHECK(in_catalog == in_header);
}

TEST_CASE("priorities follow the severity policy") {
  // err: the hand stopped or cannot be used until someone acts.
  for (const LogEvent e : {LogEvent::fault_latched, LogEvent::startup_failed, LogEvent::config_error,
                           LogEvent::link_open_failed, LogEvent::dump_failed, LogEvent::log_field_rejected}) {
    INFO(to_string(e));
    CHECK(priority(e) == LogPriority::err);
  }
  // warning: ridden out, but worth a look; every link loss and silence among them.
  for (const LogEvent e :
       {LogEvent::joint_link_lost, LogEvent::joint_link_silent, LogEvent::tactile_link_lost,
        LogEvent::tactile_link_silent, LogEvent::object_lost, LogEvent::slip, LogEvent::close_timeout,
        LogEvent::move_timeout, LogEvent::joint_crc_errors, LogEvent::joint_readings_rejected,
        LogEvent::tactile_frames_rejected, LogEvent::axes_command_dropped, LogEvent::realtime_degraded,
        LogEvent::joint_bitrate_warning}) {
    INFO(to_string(e));
    CHECK(priority(e) == LogPriority::warning);
  }
  // notice: significant changes of state.
  for (const LogEvent e :
       {LogEvent::hand_up, LogEvent::joint_link_up, LogEvent::tactile_link_up, LogEvent::fault_cleared,
        LogEvent::grasped, LogEvent::grasp_resumed, LogEvent::dump_written}) {
    INFO(to_string(e));
    CHECK(priority(e) == LogPriority::notice);
  }
  // info: routine.
  for (const LogEvent e :
       {LogEvent::daemon_starting, LogEvent::daemon_stopping, LogEvent::client_connected, LogEvent::client_left,
        LogEvent::client_dropped, LogEvent::client_lines_summarised, LogEvent::turn_refused, LogEvent::opened}) {
    INFO(to_string(e));
    CHECK(priority(e) == LogPriority::info);
  }
  for (const LogEventInfo& e : kLogEvents) CHECK(e.priority != LogPriority::debug);
}

TEST_CASE("an entry of a kind carries its ID and priority, and its stderr line is the same as before") {
  std::vector<std::string> ids;
  std::vector<LogPriority> priorities;
  std::vector<std::string> keys;
  set_log_observer([&](const LoggedEntry& entry) {
    ids.emplace_back(entry.message_id);
    priorities.push_back(entry.priority);
    for (const LogField& f : entry.fields) keys.emplace_back(f.key);
  });
  journal_log(LogEvent::fault_latched, "fault latched: bus_off", {{"FAULT", "bus_off"}, {"MESSAGE_ID", "0"}});
  journal_log(LogPriority::info, "no kind");
  set_log_observer({});
  // MESSAGE_ID comes from the kind only: one given as a field is left out, with an entry saying so.
  REQUIRE(ids.size() == 3);
  CHECK(ids[0] == message_id(LogEvent::fault_latched));
  CHECK(priorities[0] == LogPriority::err);
  CHECK(ids[1] == message_id(LogEvent::log_field_rejected));
  CHECK(ids[2].empty());
  CHECK(keys == std::vector<std::string>{"FAULT"});
  const LogField fault{"FAULT", "bus_off"};
  CHECK(format_log_line(priority(LogEvent::fault_latched), "fault latched: bus_off", {&fault, 1}) ==
        "sdh-teleopd: error: fault latched: bus_off (FAULT=bus_off)\n");
}
