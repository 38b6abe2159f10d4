// SPDX-License-Identifier: Apache-2.0
#pragma once
// Pairs the daemon's replies with the commands sent on one connection. The daemon answers every
// command with exactly one line, in order, so the oldest command still waiting owns the next
// reply; telemetry lines of `watch` come in between and are no replies. Every other line the
// daemon writes is a reply, so a line the protocol does not have still takes its command's
// place: one garbled reply does not put every later reply out of step.

#include "reply.hpp"
#include "request.hpp"

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <string_view>

namespace sdh::client {

enum class MatchOutcome : unsigned char {
  answered,     ///< an `ok` that names its command, or an `err`
  mismatched,   ///< an `ok` whose text is not that command's, or a line not in the protocol
  unsolicited,  ///< a reply while no command waits
  telemetry,    ///< a `watch` line: no reply, nothing consumed
};

struct Match {
  MatchOutcome outcome = MatchOutcome::telemetry;
  std::optional<Request> request;  ///< the command the line was taken for (answered, mismatched)
  DaemonLine line;
};

class ReplyMatcher {
 public:
  void sent(const Request& request) { waiting_.push_back(request); }
  /// Classifies `line` and, unless it is telemetry, takes the oldest waiting command off the
  /// queue.
  Match on_line(std::string_view line);

  std::size_t waiting() const { return waiting_.size(); }
  /// Turn steps sent but not yet answered: not yet in the daemon's queue.
  int unanswered_turn_steps() const;
  /// The commands of a connection that ended are never answered; returns how many there were.
  std::size_t forget_waiting();

  std::uint64_t mismatched() const { return mismatched_; }
  std::uint64_t unsolicited() const { return unsolicited_; }

 private:
  std::deque<Request> waiting_;
  std::uint64_t mismatched_ = 0;
  std::uint64_t unsolicited_ = 0;
};

}  // namespace sdh::client
