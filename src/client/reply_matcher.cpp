// SPDX-License-Identifier: Apache-2.0
#include "reply_matcher.hpp"

namespace sdh::client {

Match ReplyMatcher::on_line(std::string_view line) {
  Match match;
  match.line = classify_line(line);
  if (match.line.kind == LineKind::telemetry) return match;
  if (waiting_.empty()) {
    ++unsolicited_;
    match.outcome = MatchOutcome::unsolicited;
    return match;
  }
  match.request = waiting_.front();
  waiting_.pop_front();
  const bool fits = match.line.kind == LineKind::err ||
                    (match.line.kind == LineKind::ok && ok_answers(*match.request, match.line.text));
  if (!fits) ++mismatched_;
  match.outcome = fits ? MatchOutcome::answered : MatchOutcome::mismatched;
  return match;
}

int ReplyMatcher::unanswered_turn_steps() const {
  int steps = 0;
  for (const Request& r : waiting_) {
    if (is_turn(r.verb)) steps += r.steps;
  }
  return steps;
}

std::size_t ReplyMatcher::forget_waiting() {
  const std::size_t n = waiting_.size();
  waiting_.clear();
  return n;
}

}  // namespace sdh::client
