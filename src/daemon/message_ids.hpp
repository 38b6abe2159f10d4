// SPDX-License-Identifier: Apache-2.0
#pragma once
// The kinds of entries the daemon logs, each with its journal MESSAGE_ID and its priority
// (journal_log.hpp states the policy the priorities follow). `journalctl -u sdh-teleopd
// MESSAGE_ID=...` selects one kind; `journalctl -x` adds the explanation the catalog
// (systemd/sdh-teleop.catalog, installed in /usr/lib/systemd/catalog) gives for it.
//
// The IDs are 128-bit random numbers made once with `systemd-id128 new`. They never change: a
// kind whose meaning changes gets a new ID, and a removed kind's ID is not reused. Every ID here
// has its entry in the catalog and the catalog has no other (tests/daemon/test_message_ids.cpp).

#include "log_priority.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace sdh::daemon {

enum class LogEvent : std::uint8_t {
  daemon_starting,
  socket_listening,
  startup_failed,
  config_error,
  link_open_failed,
  joint_bitrate_warning,
  joint_bitrate_note,
  links_opened,
  realtime_degraded,
  hand_up,
  joint_link_up,
  joint_link_lost,
  joint_link_silent,
  tactile_link_up,
  tactile_link_lost,
  tactile_link_silent,
  fault_latched,
  fault_cleared,
  axes_preparing,
  axes_ready,
  axes_command_dropped,
  axes_command_stopped,
  grasped,
  nothing_grasped,
  close_timeout,
  object_lost,
  opened,
  move_timeout,
  turn_refused,
  slip,
  grasp_resumed,
  joint_crc_errors,
  joint_readings_rejected,
  tactile_frames_rejected,
  dump_written,
  dump_failed,
  client_connected,
  client_left,
  client_dropped,
  client_lines_summarised,
  daemon_stopping,
  log_field_rejected,
};

struct LogEventInfo {
  LogEvent event;
  std::string_view name;        ///< the enumerator's name
  std::string_view message_id;  ///< 32 lowercase hex digits, as MESSAGE_ID= carries it
  LogPriority priority;
};

/// How many kinds there are (log_field_rejected stays the last).
inline constexpr std::size_t kLogEventCount = static_cast<std::size_t>(LogEvent::log_field_rejected) + 1;

/// Every kind, in the enumeration's order.
inline constexpr std::array<LogEventInfo, kLogEventCount> kLogEvents{{
    // starting with its configuration
    {LogEvent::daemon_starting, "daemon_starting", "e13634a2ca98461c86207bb030a91a32", LogPriority::info},
    // the command socket, taken from systemd or made
    {LogEvent::socket_listening, "socket_listening", "5703acdf297947648097be622ee0657d", LogPriority::info},
    // something at start-up failed; the daemon exits with status 1
    {LogEvent::startup_failed, "startup_failed", "9a7d8b3f552c4203839e6805102d5167", LogPriority::err},
    // a problem in the configuration; the daemon exits with status 2
    {LogEvent::config_error, "config_error", "6745b139334041619f5c013fcbac9fb2", LogPriority::err},
    // a hand link could not be opened; tried again every 2 s
    {LogEvent::link_open_failed, "link_open_failed", "d87008f464cb4151b05d581ab771d648", LogPriority::err},
    // the CAN interface's bitrate is not the hand's (links.joints.bitrate_check = "warn")
    {LogEvent::joint_bitrate_warning, "joint_bitrate_warning", "dca74464a2994446b428402355cc273d",
     LogPriority::warning},
    // what the bitrate check found, when there was nothing to refuse
    {LogEvent::joint_bitrate_note, "joint_bitrate_note", "c8385c0a44ad4503969ab9190fc5cc7b", LogPriority::info},
    // both hand links opened
    {LogEvent::links_opened, "links_opened", "d1d2f5d87ade4a5ea1dc63cd5f60bcf0", LogPriority::info},
    // the control thread runs without part of its real-time set-up
    {LogEvent::realtime_degraded, "realtime_degraded", "af30643cb39f469d9583d3f655f4c24e", LogPriority::warning},
    // both links up: READY=1
    {LogEvent::hand_up, "hand_up", "5bb2912d936042aea5553c4bbd30d5f9", LogPriority::notice},
    // the joint link's readings flow (again)
    {LogEvent::joint_link_up, "joint_link_up", "25958453900644198920e2623e0a4f7d", LogPriority::notice},
    // the joint link was up and no longer is
    {LogEvent::joint_link_lost, "joint_link_lost", "bcf5666d9db9484d8bd8e4c94e78e9f9", LogPriority::warning},
    // the joint link has not been up for 15 s
    {LogEvent::joint_link_silent, "joint_link_silent", "1cee7ee9332a4be59b5cca231b337f98", LogPriority::warning},
    // the tactile link's frames flow (again)
    {LogEvent::tactile_link_up, "tactile_link_up", "de5ca2d0fdb145f9b470eec5ad3571f4", LogPriority::notice},
    // the tactile link was up and no longer is
    {LogEvent::tactile_link_lost, "tactile_link_lost", "9abc7cfa9998482f8538dfc775c4142f", LogPriority::warning},
    // the tactile link has not been up for 15 s
    {LogEvent::tactile_link_silent, "tactile_link_silent", "db1f442be6074e6e803bd14d33461482", LogPriority::warning},
    // a fault latched: the hand holds still until it is cleared
    {LogEvent::fault_latched, "fault_latched", "ec25deb4e9c34e23a3d52e5627bcbe9e", LogPriority::err},
    // a fault cleared
    {LogEvent::fault_cleared, "fault_cleared", "a695e39e738c40a88d9dfeb5e4c61ed6", LogPriority::notice},
    // a close or open waits for the axes' power-on and the base's turn
    {LogEvent::axes_preparing, "axes_preparing", "e5c8d2ed36634f98a052c983fa8b7af0", LogPriority::notice},
    // the axes are ready; the waiting command goes ahead
    {LogEvent::axes_ready, "axes_ready", "a0d19e58da3543b2815b544ba5aeae5f", LogPriority::info},
    // the waiting command was dropped for a fault or a lost link
    {LogEvent::axes_command_dropped, "axes_command_dropped", "3134f925a3a041b29fca6b5fa0b1d934", LogPriority::warning},
    // the waiting command was dropped by stop
    {LogEvent::axes_command_stopped, "axes_command_stopped", "47f67f8c426d45dab61ff1f35a980829", LogPriority::info},
    // the grasp is established
    {LogEvent::grasped, "grasped", "f9e62bed0d8f4e23a0bc795fba1df2fc", LogPriority::notice},
    // a close met no object
    {LogEvent::nothing_grasped, "nothing_grasped", "e8f767f915ef4ce7b09e5a49c7acca02", LogPriority::notice},
    // a close found no grasp in time
    {LogEvent::close_timeout, "close_timeout", "0fd5def060204df88df94bf36f928792", LogPriority::warning},
    // the pads no longer feel the object
    {LogEvent::object_lost, "object_lost", "f41ebe29ef3f433d9e900da3288dcc72", LogPriority::warning},
    // the hand opened
    {LogEvent::opened, "opened", "98160f9405654f70b43e1c567b98a082", LogPriority::info},
    // a motion did not settle in time
    {LogEvent::move_timeout, "move_timeout", "5c22be0e697c4fc9b64d1e352de3b749", LogPriority::warning},
    // a turn was refused, with its reason
    {LogEvent::turn_refused, "turn_refused", "7e74ea5e57794cfba56e001114fda2e4", LogPriority::info},
    // the object slipped
    {LogEvent::slip, "slip", "1cc5ccbdb6764203ab78b74373e04a23", LogPriority::warning},
    // the grasp held before a restart was taken up again
    {LogEvent::grasp_resumed, "grasp_resumed", "bde4deacc2354860a9efd9ca5c85f42e", LogPriority::notice},
    // RS-232 replies or requests with a bad CRC16
    {LogEvent::joint_crc_errors, "joint_crc_errors", "bdfb5a28e5384ccea66aa4e83950a7d3", LogPriority::warning},
    // joint readings the reading gate did not believe
    {LogEvent::joint_readings_rejected, "joint_readings_rejected", "f75cc05fad734336bcdb5f225a8f0ce5",
     LogPriority::warning},
    // tactile frames the frame gate did not believe
    {LogEvent::tactile_frames_rejected, "tactile_frames_rejected", "3b5b055454b04fb1ae4a60c36c074fb5",
     LogPriority::warning},
    // a flight recorder dump was written
    {LogEvent::dump_written, "dump_written", "5b1bc73251954d309247c4713bda10e7", LogPriority::notice},
    // a flight recorder dump could not be written
    {LogEvent::dump_failed, "dump_failed", "6692fd44f2594090bd7a87113cfed647", LogPriority::err},
    // a client connected to the command socket
    {LogEvent::client_connected, "client_connected", "d1ef38679b1846efacbec304f6bdb838", LogPriority::info},
    // a client disconnected
    {LogEvent::client_left, "client_left", "edabc329c78242eeab134df20b4035d4", LogPriority::info},
    // the daemon disconnected a client (idle, slow, or a socket error)
    {LogEvent::client_dropped, "client_dropped", "fc8c78ae1ab6437fb503b4d34128c14f", LogPriority::info},
    // per-connection lines beyond the window's bound, summed up
    {LogEvent::client_lines_summarised, "client_lines_summarised", "89f4e4f3281042499e606ef748d34474",
     LogPriority::info},
    // stopping on SIGTERM or SIGINT
    {LogEvent::daemon_stopping, "daemon_stopping", "1b09daad717d40dfb1a8cdf31810fc14", LogPriority::info},
    // a log entry's field had an invalid name and was left out
    {LogEvent::log_field_rejected, "log_field_rejected", "18b0a405c70147ea95cb25363be8a432", LogPriority::err},
}};

constexpr const LogEventInfo& info(LogEvent event) { return kLogEvents[static_cast<std::size_t>(event)]; }
constexpr std::string_view message_id(LogEvent event) { return info(event).message_id; }
constexpr LogPriority priority(LogEvent event) { return info(event).priority; }
constexpr std::string_view to_string(LogEvent event) { return info(event).name; }

/// The kind named `name` ("fault_latched"), if any.
constexpr std::optional<LogEvent> log_event_named(std::string_view name) {
  for (const LogEventInfo& e : kLogEvents) {
    if (e.name == name) return e.event;
  }
  return std::nullopt;
}

namespace detail {
constexpr bool log_events_in_order() {
  for (std::size_t i = 0; i < kLogEvents.size(); ++i) {
    if (static_cast<std::size_t>(kLogEvents[i].event) != i) return false;
  }
  return true;
}
}  // namespace detail
static_assert(detail::log_events_in_order(), "kLogEvents lists every LogEvent once, in order");

}  // namespace sdh::daemon
