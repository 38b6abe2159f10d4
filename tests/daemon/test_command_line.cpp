// SPDX-License-Identifier: Apache-2.0
// The command socket's line protocol.
#include "command_line.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace sdh::daemon;

TEST_CASE("each verb parses, with its argument where it takes one", "[command_line]") {
  CHECK(parse_command_line("close").command->verb == Verb::close);
  CHECK(parse_command_line("open\r").command->verb == Verb::open);
  CHECK(parse_command_line("  stop  ").command->verb == Verb::stop);
  CHECK(parse_command_line("watch").command->verb == Verb::watch);
  CHECK(parse_command_line("clear").command->verb == Verb::clear);
  CHECK(parse_command_line("help").command->verb == Verb::help);
  const auto cw = parse_command_line("cw");
  CHECK(cw.command->verb == Verb::cw);
  CHECK(cw.command->steps == 1);
  const auto ccw = parse_command_line("ccw\t20");
  CHECK(ccw.command->verb == Verb::ccw);
  CHECK(ccw.command->steps == 20);
  CHECK(parse_command_line("cw 100").command->steps == 100);
  CHECK_FALSE(parse_command_line("status").command->json);
  CHECK(parse_command_line("status --json").command->json);
}

TEST_CASE("a blank line is neither a command nor an error", "[command_line]") {
  for (const char* line : {"", "   ", "\r", "\t \r"}) {
    const auto r = parse_command_line(line);
    CHECK(r.blank);
    CHECK_FALSE(r.command);
  }
}

TEST_CASE("bad input is refused with its code and the offending word", "[command_line]") {
  const struct {
    const char* line;
    CommandError error;
    const char* offending;
  } cases[] = {
      {"turn", CommandError::unknown_command, "turn"},
      {"CLOSE", CommandError::unknown_command, "CLOSE"},
      {"cw 0", CommandError::bad_argument, "0"},
      {"cw 101", CommandError::bad_argument, "101"},
      {"cw -3", CommandError::bad_argument, "-3"},
      {"cw 3x", CommandError::bad_argument, "3x"},
      {"cw 99999999999999999999", CommandError::bad_argument, "99999999999999999999"},
      {"ccw 2 3", CommandError::bad_argument, "3"},
      {"close now", CommandError::bad_argument, "now"},
      {"status --yaml", CommandError::bad_argument, "--yaml"},
  };
  for (const auto& c : cases) {
    INFO(c.line);
    const auto r = parse_command_line(c.line);
    CHECK_FALSE(r.command);
    CHECK_FALSE(r.blank);
    CHECK(r.error == c.error);
    CHECK(r.offending == c.offending);
  }
  const std::string long_line(kMaxLineBytes + 1, 'x');
  CHECK(parse_command_line(long_line).error == CommandError::line_too_long);
  CHECK(parse_command_line(std::string(kMaxLineBytes - 3, ' ') + "cw").command);
}

TEST_CASE("the error codes are stable", "[command_line]") {
  CHECK(static_cast<int>(CommandError::unknown_command) == 1);
  CHECK(static_cast<int>(CommandError::bad_argument) == 2);
  CHECK(static_cast<int>(CommandError::line_too_long) == 3);
}
