// SPDX-License-Identifier: Apache-2.0
// Replies from the daemon: classified, checked against their command, and matched in order.
#include "reply.hpp"
#include "reply_matcher.hpp"

#include <catch2/catch.hpp>

using namespace sdh::client;

TEST_CASE("ok, err, telemetry and lines the protocol does not have", "[client][reply]") {
  DaemonLine l = classify_line("ok cw 3 queued=5");
  CHECK(l.kind == LineKind::ok);
  CHECK(l.text == "cw 3 queued=5");

  l = classify_line("err 5 queue_full: 60 steps would wait, at most 50");
  CHECK(l.kind == LineKind::err);
  CHECK(l.error_code == 5);
  CHECK(l.text == "queue_full: 60 steps would wait, at most 50");
  l = classify_line("err 6");
  CHECK(l.kind == LineKind::err);
  CHECK(l.error_code == 6);
  CHECK(l.text.empty());

  CHECK(classify_line("{\"tick\":1}").kind == LineKind::telemetry);
  for (const char* odd : {"", "okay", "ok\tclose", "OK close", "err", "err x refused", "err 5x", "err -1 no",
                          "err 0 zero", "error 5 x", "hello"}) {
    INFO(odd);
    CHECK(classify_line(odd).kind == LineKind::unexpected);
  }
  CHECK(classify_line("ok").kind == LineKind::ok);
}

TEST_CASE("error codes have their README names", "[client][reply]") {
  CHECK(std::string(error_code_name(1)) == "unknown_command");
  CHECK(std::string(error_code_name(5)) == "queue_full");
  CHECK(std::string(error_code_name(6)) == "refused");
  CHECK(std::string(error_code_name(9)) == "busy");
  CHECK(std::string(error_code_name(10)) == "not_allowed");
  CHECK(std::string(error_code_name(11)) == "dump_failed");
  CHECK(std::string(error_code_name(0)) == "unknown");
  CHECK(std::string(error_code_name(12)) == "unknown");
}

TEST_CASE("an ok reply answers only its own command", "[client][reply]") {
  CHECK(ok_answers({Verb::close}, "close"));
  CHECK_FALSE(ok_answers({Verb::close}, "open"));
  CHECK_FALSE(ok_answers({Verb::close}, "closed"));
  CHECK(ok_answers({Verb::stop}, "stop cancelled=4"));
  CHECK(ok_answers({Verb::watch}, "watch"));
  CHECK(ok_answers({Verb::clear}, "clear"));
  CHECK(ok_answers({Verb::dump}, "dump /var/lib/sdh-teleop/flight/f.sdhflt records=700 seconds=7.00"));
  CHECK_FALSE(ok_answers({Verb::dump}, "clear"));
  CHECK(ok_answers({Verb::cw, 3}, "cw 3 queued=7"));
  CHECK_FALSE(ok_answers({Verb::cw, 3}, "cw 1 queued=7"));
  CHECK_FALSE(ok_answers({Verb::cw, 3}, "ccw 3 queued=7"));
  CHECK_FALSE(ok_answers({Verb::ccw, 1}, "ccw 1"));
  CHECK(ok_answers({Verb::status}, "state=grasp grasped=true phi_deg=-1.25"));
  CHECK_FALSE(ok_answers({Verb::status}, "{\"tick\":1}"));
  CHECK(ok_answers({Verb::status, 1, true}, "{\"tick\":1}"));
  CHECK_FALSE(ok_answers({Verb::status, 1, true}, "state=grasp"));
  CHECK(ok_answers({Verb::help}, "close open cw [n] ccw [n] stop status [--json] watch clear help"));
}

TEST_CASE("replies pair with commands in order, telemetry in between", "[client][reply]") {
  ReplyMatcher m;
  m.sent({Verb::watch});
  m.sent({Verb::cw, 2});
  m.sent({Verb::close});
  CHECK(m.unanswered_turn_steps() == 2);

  Match r = m.on_line("ok watch");
  CHECK(r.outcome == MatchOutcome::answered);
  CHECK(r.request == Request{Verb::watch});
  CHECK(m.on_line("{\"tick\":7}").outcome == MatchOutcome::telemetry);
  CHECK(m.waiting() == 2);
  r = m.on_line("ok cw 2 queued=2");
  CHECK(r.outcome == MatchOutcome::answered);
  CHECK(r.request == Request{Verb::cw, 2});
  CHECK(m.unanswered_turn_steps() == 0);
  r = m.on_line("err 6 already_grasped");
  CHECK(r.outcome == MatchOutcome::answered);
  CHECK(r.request == Request{Verb::close});
  CHECK(r.line.error_code == 6);

  CHECK(m.on_line("ok close").outcome == MatchOutcome::unsolicited);
  CHECK(m.unsolicited() == 1);
}

TEST_CASE("a wrong or garbled reply still takes its command's place", "[client][reply]") {
  ReplyMatcher m;
  m.sent({Verb::open});
  m.sent({Verb::stop});
  m.sent({Verb::clear});
  Match r = m.on_line("ok close");
  CHECK(r.outcome == MatchOutcome::mismatched);
  CHECK(r.request == Request{Verb::open});
  r = m.on_line("garbage");
  CHECK(r.outcome == MatchOutcome::mismatched);
  CHECK(r.request == Request{Verb::stop});
  // The next reply pairs with the right command.
  CHECK(m.on_line("ok clear").outcome == MatchOutcome::answered);
  CHECK(m.mismatched() == 2);
  m.sent({Verb::ccw, 5});
  CHECK(m.forget_waiting() == 1);
  CHECK(m.unanswered_turn_steps() == 0);
}

TEST_CASE("requests on the wire", "[client][reply]") {
  CHECK(to_line({Verb::close}) == "close\n");
  CHECK(to_line({Verb::cw, 1}) == "cw 1\n");
  CHECK(to_line({Verb::ccw, 100}) == "ccw 100\n");
  CHECK(to_line({Verb::status}) == "status\n");
  CHECK(to_line({Verb::status, 1, true}) == "status --json\n");
  CHECK(to_line({Verb::help}) == "help\n");
}
