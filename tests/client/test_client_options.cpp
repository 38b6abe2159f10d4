// SPDX-License-Identifier: Apache-2.0
// The sdh-teleop command line: commands, their arguments, the socket's precedence, usage errors.
#include "client_options.hpp"
#include "exit_status.hpp"
#include "unix_connection.hpp"

#include "sdh/version.hpp"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using namespace sdh::client;

namespace {

ParsedOptions parse(const std::vector<std::string>& args, const char* env = nullptr) {
  return parse_client_options(args, env);
}

ClientOptions ok(const std::vector<std::string>& args, const char* env = nullptr) {
  const ParsedOptions p = parse(args, env);
  INFO(p.message);
  REQUIRE(p.options);
  return *p.options;
}

}  // namespace

TEST_CASE("each command becomes its request", "[client][options]") {
  CHECK(ok({"close"}).request == Request{Verb::close});
  CHECK(ok({"open"}).request == Request{Verb::open});
  CHECK(ok({"stop"}).request == Request{Verb::stop});
  CHECK(ok({"clear"}).request == Request{Verb::clear});
  CHECK(ok({"help"}).request == Request{Verb::help});
  CHECK(ok({"dump"}).request == Request{Verb::dump});
  CHECK(ok({"cw"}).request == Request{Verb::cw, 1});
  CHECK(ok({"cw", "7"}).request == Request{Verb::cw, 7});
  CHECK(ok({"ccw", "100"}).request == Request{Verb::ccw, 100});
  CHECK(ok({"status"}).request == Request{Verb::status, 1, false});
  CHECK(ok({"status", "--json"}).request == Request{Verb::status, 1, true});
  CHECK(ok({"close"}).mode == Mode::command);
  CHECK(ok({"watch"}).mode == Mode::watch);
  CHECK(ok({"watch"}).request == Request{Verb::watch});
}

TEST_CASE("record takes a file and optional seconds", "[client][options]") {
  const ClientOptions r = ok({"record", "out.csv", "--seconds", "2.5"});
  CHECK(r.mode == Mode::record);
  CHECK(r.request == Request{Verb::watch});
  CHECK(r.record_path == "out.csv");
  CHECK(r.record_seconds == 2.5);
  CHECK_FALSE(ok({"record", "out.csv"}).record_seconds);
}

TEST_CASE("calibrate takes the pad's finger, the mass and optional seconds, and watches", "[client][options]") {
  const ClientOptions c = ok({"calibrate", "--pad", "2", "--mass-g", "200", "--seconds", "3"});
  CHECK(c.mode == Mode::calibrate);
  CHECK(c.request == Request{Verb::watch});
  CHECK(c.calibration.finger == 2);
  CHECK(c.calibration.mass_g == 200.0);
  CHECK(c.calibration.seconds == 3.0);
  CHECK(ok({"calibrate", "--pad", "0", "--mass-g", "150.5"}).calibration.seconds == 5.0);
}

TEST_CASE("no command, or ui, is the interactive view", "[client][options]") {
  CHECK(ok({}).mode == Mode::interactive);
  CHECK(ok({"ui"}).mode == Mode::interactive);
  CHECK(ok({"--socket", "/tmp/s"}).mode == Mode::interactive);
}

TEST_CASE("the socket: --socket wins over SDH_TELEOP_SOCKET, which wins over the default", "[client][options]") {
  CHECK(ok({"close"}).socket_path == kDefaultSocketPath);
  CHECK(ok({"close"}, "").socket_path == kDefaultSocketPath);
  CHECK(ok({"close"}, "/env/sock").socket_path == "/env/sock");
  CHECK(ok({"--socket", "/flag/sock", "close"}, "/env/sock").socket_path == "/flag/sock");
  CHECK(ok({"close", "--socket", "/after/sock"}).socket_path == "/after/sock");  // after the command too
  CHECK(ok({"--timeout", "0.5", "status"}).timeout_s == 0.5);
}

TEST_CASE("usage errors exit 2 with a message, --help exits 0 with the exit statuses", "[client][options]") {
  for (const std::vector<std::string>& bad :
       std::vector<std::vector<std::string>>{{"cw", "0"},
                                             {"cw", "101"},
                                             {"ccw", "two"},
                                             {"cw", "1", "2"},
                                             {"jump"},
                                             {"close", "--json"},
                                             {"record"},
                                             {"record", "f.csv", "--seconds", "0"},
                                             {"record", "f.csv", "--seconds", "x"},
                                             {"--timeout", "-1", "close"},
                                             {"--socket"},
                                             {"close", "open"},
                                             {"calibrate"},
                                             {"calibrate", "--pad", "0"},
                                             {"calibrate", "--mass-g", "200"},
                                             {"calibrate", "--pad", "1", "--mass-g", "200"},
                                             {"calibrate", "--pad", "0", "--mass-g", "0"},
                                             {"calibrate", "--pad", "0", "--mass-g", "5000"},
                                             {"calibrate", "--pad", "0", "--mass-g", "200", "--seconds", "0.5"}}) {
    const ParsedOptions p = parse(bad);
    INFO(Catch::Detail::stringify(bad) << " -> " << p.message);
    CHECK_FALSE(p.options);
    CHECK(p.exit_status == kExitUsage);
    CHECK(p.message.starts_with("sdh-teleop: "));
  }
  const ParsedOptions help = parse({"--help"});
  CHECK_FALSE(help.options);
  CHECK(help.exit_status == kExitOk);
  CHECK(help.message.find("Exit statuses") != std::string::npos);
  CHECK(help.message.find("4  the connection was lost") != std::string::npos);
  CHECK(help.message.find("record") != std::string::npos);
  CHECK(help.message.find("7  calibrate: the readings give no scale") != std::string::npos);
  CHECK(help.message.find("--version") != std::string::npos);
}

TEST_CASE("a value out of range is named with its range, as a person writes it", "[client][options]") {
  const auto said = [](const std::string& what) {
    return "sdh-teleop: " + what + "\nRun with --help for more information.\n";
  };
  CHECK(parse({"--timeout", "-1", "close"}).message == said("--timeout: '-1' is not a number > 0"));
  CHECK(parse({"cw", "0"}).message ==
        said("N: '0' is not a number in [1, " + std::to_string(kMaxStepsPerTurnCommand) + "]"));
  CHECK(parse({"calibrate", "--pad", "0", "--mass-g", "5000"}).message ==
        said("--mass-g: '5000' is not a number in [10, 2000]"));
  CHECK(parse({"record", "f.csv", "--seconds", "0"}).message == said("--seconds: '0' is not a number > 0"));
}

TEST_CASE("the version exits 0 with the project's, an unknown option is named", "[client][options]") {
  const ParsedOptions version = parse({"--version"});
  CHECK_FALSE(version.options);
  CHECK(version.exit_status == kExitOk);
  CHECK(version.message == std::string("sdh-teleop ") + sdh::kVersion + "\n");
  const ParsedOptions bogus = parse({"--bogus"});
  CHECK(bogus.exit_status == kExitUsage);
  CHECK(bogus.message.find("--bogus") != std::string::npos);
}
