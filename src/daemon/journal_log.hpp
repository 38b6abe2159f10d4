// SPDX-License-Identifier: Apache-2.0
#pragma once
// The daemon's log for its non-real-time threads: one entry per call, with a priority and a few
// KEY=value fields that journalctl can select on (`journalctl -u sdh-teleopd FAULT=bus_off`).
//
// Where an entry goes is decided once, the way systemd documents it (systemd.exec(5),
// $JOURNAL_STREAM): when stderr is the stream systemd connected to the journal, the entry is
// sent to journald as structured fields (sd_journal_send); otherwise, or when journald cannot
// be reached, it is one readable line on stderr:
//   sdh-teleopd: warning: tactile link down (FAULT=tactile_stale CODE=2)
//
// How the daemon uses it: every entry is of one kind (message_ids.hpp), which gives it its
// MESSAGE_ID= (in the journal only; the stderr line is the same without it) and its priority:
//   journal_log(LogEvent::fault_latched, "fault latched: tactile_stale",
//               {{"FAULT", "tactile_stale"}, {"FAULT_CODE", "2"}});
//
// The priorities, by what the operator has to do (one policy for every kind):
//   err      the hand cannot be used, or stopped moving, until someone acts: a fault latched
//            (the hand holds still until `clear`), a link that cannot be opened, a start that
//            failed, a configuration error, a flight recorder dump not written.
//   warning  something went wrong that the daemon rides out but an operator should look at: a
//            link lost or silent, the object lost or slipping, a close or motion timed out, a
//            waiting command dropped, bad CRCs or implausible readings on the joint link, a
//            real-time set-up that is only partly there, a bitrate that does not match.
//   notice   a normal but significant change of state: the hand up, a link up again, a fault
//            cleared, a grasp established or resumed, the axes being prepared, a dump written.
//   info     routine: start and stop, the socket and the links opened, clients coming and
//            going, the hand opened, a turn refused (the refusal is the core doing its job).
//   debug    unused.
// The real-time thread never calls it (it formats on the heap and makes system calls): it
// publishes events through its queues, and a non-real-time thread logs them. Any thread may
// call it; entries are never interleaved.

#include "log_priority.hpp"
#include "message_ids.hpp"

#include <sys/types.h>

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>

namespace sdh::daemon {

const char* to_string(LogPriority priority);  ///< "error", "warning", "notice", "info", "debug"

/// One extra journal field. Keys are journal field names: A–Z, 0–9 and '_', not starting with
/// '_' or a digit, at most 64 characters. Values are any text.
struct LogField {
  std::string_view key;
  std::string_view value;
};

/// The identifier of every entry (SYSLOG_IDENTIFIER=, and the stderr line's first word).
inline constexpr std::string_view kLogIdentifier = "sdh-teleopd";

/// Logs one entry. A field whose key is not a valid journal field name is left out of it, and
/// an error entry names the key and the message it belonged to (counted by rejected_log_fields).
void journal_log(LogPriority priority, std::string_view message, std::span<const LogField> fields);
inline void journal_log(LogPriority priority, std::string_view message, std::initializer_list<LogField> fields = {}) {
  journal_log(priority, message, std::span<const LogField>(fields.begin(), fields.size()));
}

/// Logs one entry of kind `event`: its priority is the kind's, and under journald it carries
/// MESSAGE_ID=, the kind's ID. `fields` as above (MESSAGE_ID among them is left out).
void journal_log(LogEvent event, std::string_view message, std::span<const LogField> fields);
inline void journal_log(LogEvent event, std::string_view message, std::initializer_list<LogField> fields = {}) {
  journal_log(event, message, std::span<const LogField>(fields.begin(), fields.size()));
}

/// Whether entries go to journald as structured fields (stderr is the journal stream), rather
/// than as lines on stderr.
bool journal_log_is_structured();

/// One entry as journal_log sends it: for tests that check what a caller logs.
struct LoggedEntry {
  LogPriority priority;
  std::string_view message_id;  ///< empty for an entry logged without a kind
  std::string_view message;
  std::span<const LogField> fields;
};
/// For tests: while set (non-empty), every entry goes to `observer` instead of journald or
/// stderr. Set and reset it on one thread while no other logs.
void set_log_observer(std::function<void(const LoggedEntry&)> observer);

/// Fields left out of entries so far for their keys.
std::uint64_t rejected_log_fields();

/// Whether `key` may name a journal field.
bool is_journal_field_name(std::string_view key);

/// The stderr line of an entry, newline included: "sdh-teleopd: warning: message (KEY=value
/// KEY=\"two words\")". Newlines inside the message or a value are written as "\n" so that the
/// entry stays one line; values with blanks or quotes are quoted.
std::string format_log_line(LogPriority priority, std::string_view message, std::span<const LogField> fields);

/// Whether `journal_stream` (the value of $JOURNAL_STREAM, "DEVICE:INODE" in decimal; null when
/// unset) names the file open on `fd`. Only then is that fd connected to the journal: a service
/// whose stderr was redirected elsewhere inherits the variable all the same.
bool fd_is_journal_stream(const char* journal_stream, int fd);

}  // namespace sdh::daemon
