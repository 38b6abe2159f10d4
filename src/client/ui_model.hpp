// SPDX-License-Identifier: Apache-2.0
#pragma once
// What the interactive view shows and which keys become commands, without any terminal code:
// fed with the daemon's lines, the connection's ups and downs and the time, it gives the rows to
// draw and the requests to send. Keeps what a single telemetry line does not: the daemon's
// configured limits, the orientation across the daemon's fresh starts, the last refusal until the
// operator's next command, the last event, and the last reply and error for a while.

#include "daemon_limits.hpp"
#include "orientation_view.hpp"
#include "reply_matcher.hpp"
#include "request.hpp"
#include "telemetry_record.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sdh::client {

/// The operator's keys, as commands.
enum class Action : unsigned char { close, open, cw, ccw, stop, clear };

/// Turn keys are not sent while this many steps wait (queued in the daemon, or sent and not
/// yet answered): a held key's auto-repeat must not build up turns the operator no longer wants.
constexpr int kMaxWaitingTurnSteps = 3;

/// How long the last reply and the last error stay on screen: long enough to read, short enough
/// that an old error is not taken for a present one. Latched faults have a row of their own.
constexpr double kReplyShown_s = 5.0;
constexpr double kErrorShown_s = 15.0;
/// Readings older than this are stale until the daemon says its own max_input_age_s: the
/// shipped configuration's, the age the core stops acting on them at.
constexpr double kDefaultStaleAfter_s = 0.25;

enum class Tone : unsigned char { normal, good, warning, alert };

struct ViewRow {
  std::string label;
  std::string value;
  Tone tone = Tone::normal;
};

extern const char* const kKeyHelp;

class UiModel {
 public:
  explicit UiModel(std::string socket_path) : socket_path_(std::move(socket_path)) {}

  /// A new connection: returns what to send on it first, the `status --json` that carries the
  /// daemon's limits and the `watch`.
  std::vector<Request> on_connected();
  /// The connection ended; what it showed is no longer current, and the commands still
  /// waiting will never be answered.
  void on_disconnected(const std::string& reason);
  /// An attempt to connect failed; another follows.
  void on_unreachable(const std::string& reason);

  /// A key: the request to send now, or none (not connected, or too many turn steps waiting).
  std::optional<Request> on_action(Action action);
  /// A request returned by on_action() could not be sent.
  void on_send_failed(const Request& request, const std::string& reason);
  /// One line from the daemon.
  void on_line(std::string_view line);
  /// The time now on a monotonic clock, in seconds; every event after it happened now. Ages
  /// on screen count on from the last telemetry line by it, and replies and errors expire by it.
  void set_time(double now_s);

  std::vector<ViewRow> rows() const;
  /// Whether anything shown changed since mark_drawn().
  bool changed() const { return changed_; }
  void mark_drawn() { changed_ = false; }

  bool connected() const { return connected_; }
  std::uint64_t skipped_turn_keys() const { return skipped_turn_keys_; }
  std::uint64_t bad_telemetry_lines() const { return bad_telemetry_lines_; }

 private:
  void on_reply(const Match& match);
  void on_telemetry(std::string_view line);
  void set_error(std::string text);
  int waiting_turn_steps() const;
  double stale_after_s() const;
  /// A link's data age now: its age in the last record and the time since that record came.
  std::optional<double> age_now(const std::optional<double>& age_in_record) const;
  bool stale(const std::optional<double>& age_in_record) const;

  /// A reply or an error, with the time it came.
  struct Message {
    std::string text;
    double at_s = 0.0;
  };
  std::string shown(const Message& message, double for_s) const;

  std::string socket_path_;
  bool connected_ = false;
  bool changed_ = true;
  std::string connection_text_ = "connecting";
  std::uint64_t failed_attempts_ = 0;
  ReplyMatcher matcher_;
  double now_s_ = 0.0;
  std::optional<TelemetryRecord> telemetry_;
  double telemetry_at_s_ = 0.0;
  std::optional<DaemonLimits> limits_;
  OrientationView orientation_;
  /// The queue length of the latest news: a telemetry line or an `ok cw N queued=Q` reply.
  int queued_steps_ = 0;
  std::string refusal_;     ///< empty: none since the last command
  std::string last_event_;  ///< with its time
  Message last_reply_;
  Message last_error_;
  std::uint64_t skipped_turn_keys_ = 0;
  std::uint64_t bad_telemetry_lines_ = 0;
};

}  // namespace sdh::client
