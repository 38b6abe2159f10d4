// SPDX-License-Identifier: Apache-2.0
// Reading `candump -L` logs, as sdh-candump does.
#include "candump_log.hpp"

#include <catch2/catch.hpp>

using namespace sdh::tools;
using Catch::Detail::Approx;

TEST_CASE("a logged SDH2 frame", "[candump_log]") {
  const LogLine l = parse_candump_line("(1700000000.123456) vcan0 02A#851D070000000000\n");
  REQUIRE(l.ok);
  CHECK(l.logged.time_s == Approx(1700000000.123456));
  CHECK(l.logged.interface == "vcan0");
  CHECK(l.logged.frame.id == 0x02A);
  CHECK(l.logged.frame.length == 8);
  CHECK(l.logged.frame.data[0] == 0x85);
  CHECK(l.logged.frame.data[1] == 0x1D);
  CHECK_FALSE(l.logged.extended);
}

TEST_CASE("empty, remote and extended frames", "[candump_log]") {
  const LogLine empty = parse_candump_line("(0.5) can0 02B#");
  REQUIRE(empty.ok);
  CHECK(empty.logged.frame.length == 0);
  const LogLine remote = parse_candump_line("(0.5) can0 02B#R");
  REQUIRE(remote.ok);
  CHECK(remote.logged.remote);
  const LogLine extended = parse_candump_line("(0.5) can0 1234ABCD#00ff");
  REQUIRE(extended.ok);
  CHECK(extended.logged.extended);
  CHECK(extended.logged.frame.id == 0x1234ABCD);
  CHECK(extended.logged.frame.data[1] == 0xFF);
}

TEST_CASE("malformed lines say what is wrong", "[candump_log]") {
  const struct {
    const char* line;
    const char* complaint;
  } cases[] = {
      {"vcan0 02A#00", "timestamp"},
      {"(abc) vcan0 02A#00", "not a number"},
      {"(1.0) vcan0 02A00", "no '#'"},
      {"(1.0) vcan0 2A#00", "3 or 8 hex digits"},
      {"(1.0) vcan0 G2A#00", "not hexadecimal"},
      {"(1.0) vcan0 800#00", "out of range"},
      {"(1.0) vcan0 02A#000", "whole bytes"},
      {"(1.0) vcan0 02A#000102030405060708", "whole bytes"},
      {"(1.0) vcan0 02A#zz", "not hexadecimal"},
      {"(1.0) vcan0 02A##1aa", "CAN FD"},
      {"(1.0)", "interface"},
  };
  for (const auto& c : cases) {
    const LogLine l = parse_candump_line(c.line);
    INFO(c.line << " -> " << l.error);
    CHECK_FALSE(l.ok);
    CHECK(l.error.find(c.complaint) != std::string::npos);
  }
}
