// SPDX-License-Identifier: Apache-2.0
// The sdh-sim command line: defaults, every flag, and the errors that make it exit 2.
#include "sdh/sim/sim_options.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <string>

using namespace sdh::sim;

namespace {

/// The error of `args`: CLI11's, naming the option first, then the value refused and what it
/// should have been.
bool refused(const std::vector<std::string>& args, const std::string& option, const std::string& value) {
  const std::string error = parse_sim_options(args).error;
  const bool named = error.rfind(option + ": '" + value + "' is not ", 0) == 0;
  if (!named) UNSCOPED_INFO("error: " << error);
  return named;
}

}  // namespace

TEST_CASE("sdh-sim options default to vcan0 and the emulator's ports") {
  const ParsedOptions parsed = parse_sim_options({"--scenario", "a.toml"});
  REQUIRE(parsed.options);
  CHECK(parsed.options->scenario_path == "a.toml");
  CHECK(parsed.options->transport == Transport::can);
  CHECK(parsed.options->interface == "vcan0");
  CHECK(parsed.options->sdh2_port == 2323);
  CHECK(parsed.options->tactile_port == 13000);
  CHECK(parsed.options->seconds == 0.0);
  CHECK(parsed.options->truth_path.empty());
  CHECK(parsed.options->truth_socket_path.empty());
  CHECK(parsed.options->tactile_boot_s == 8.0);
  CHECK(parsed.options->tactile_dropout_end_s == parsed.options->tactile_dropout_start_s);
  CHECK(parsed.options->tactile_drop_rate == 0.0);
  CHECK(parsed.options->bus_fault == BusFault::none);
  CHECK_FALSE(parsed.options->unpowered);
  CHECK(parsed.options->base_deg == 90.0);
  CHECK(parsed.options->pad_scale == std::array<double, 2>{1.0, 1.0});
  CHECK(parsed.options->pad_load_n == std::array<double, 2>{0.0, 0.0});
}

TEST_CASE("sdh-sim options take a fingertip pad's scale and a weight on it, by SDH2 finger") {
  const ParsedOptions parsed =
      parse_sim_options({"--scenario", "a", "--pad-scale", "0=0.7", "--pad-load", "0=1.962", "--pad-scale", "2=1.25"});
  REQUIRE(parsed.options);
  CHECK(parsed.options->pad_scale == std::array<double, 2>{0.7, 1.25});
  CHECK(parsed.options->pad_load_n == std::array<double, 2>{1.962, 0.0});
  for (const char* bad : {"1=0.7", "0=0", "0=11", "0.7", "0=", "=0.7", "0=x", "00=0.7"}) {
    CAPTURE(bad);
    CHECK(refused({"--scenario", "a", "--pad-scale", bad}, "--pad-scale", bad));
  }
  for (const char* bad : {"1=2", "2=-1", "2=31", "2"}) {
    CAPTURE(bad);
    CHECK(refused({"--scenario", "a", "--pad-load", bad}, "--pad-load", bad));
  }
}

TEST_CASE("sdh-sim options take every flag") {
  const ParsedOptions parsed = parse_sim_options({"--scenario",
                                                  "b.toml",
                                                  "--tcp",
                                                  "--sdh2-port",
                                                  "4000",
                                                  "--tactile-port",
                                                  "4001",
                                                  "--truth",
                                                  "t.jsonl",
                                                  "--seconds",
                                                  "2.5",
                                                  "--drop-rate",
                                                  "0.01",
                                                  "--corrupt-rate",
                                                  "0.002",
                                                  "--fault-seed",
                                                  "7",
                                                  "--truth-rate",
                                                  "10",
                                                  "--duplicate-rate",
                                                  "0.003",
                                                  "--delay-rate",
                                                  "0.004",
                                                  "--delay-ms",
                                                  "120",
                                                  "--rates-paused",
                                                  "--silence",
                                                  "5,8.5",
                                                  "--tactile-boot-s",
                                                  "0.25",
                                                  "--tactile-dropout",
                                                  "3,4.5",
                                                  "--tactile-drop-rate",
                                                  "0.1",
                                                  "--truth-socket",
                                                  "/run/t.sock",
                                                  "--unpowered",
                                                  "--base-deg",
                                                  "60"});
  REQUIRE(parsed.options);
  const SimOptions& o = *parsed.options;
  CHECK(o.transport == Transport::tcp);
  CHECK(o.sdh2_port == 4000);
  CHECK(o.tactile_port == 4001);
  CHECK(o.truth_path == "t.jsonl");
  CHECK(o.seconds == 2.5);
  CHECK(o.drop_rate == 0.01);
  CHECK(o.corrupt_rate == 0.002);
  CHECK(o.fault_seed == 7);
  CHECK(o.truth_rate_hz == 10.0);
  CHECK(o.duplicate_rate == 0.003);
  CHECK(o.delay_rate == 0.004);
  CHECK(o.delay_s == 0.12);
  CHECK(o.rates_paused);
  CHECK(o.silence_start_s == 5.0);
  CHECK(o.silence_end_s == 8.5);
  CHECK(o.tactile_boot_s == 0.25);
  CHECK(o.tactile_dropout_start_s == 3.0);
  CHECK(o.tactile_dropout_end_s == 4.5);
  CHECK(o.tactile_drop_rate == 0.1);
  CHECK(o.truth_socket_path == "/run/t.sock");
  CHECK(o.unpowered);
  CHECK(o.base_deg == 60.0);
}

TEST_CASE("sdh-sim options take a CAN bus fault window") {
  const ParsedOptions parsed = parse_sim_options({"--scenario", "a", "--error-frames", "bus-off,2,3.5"});
  REQUIRE(parsed.options);
  CHECK(parsed.options->bus_fault == BusFault::bus_off);
  CHECK(parsed.options->bus_fault_start_s == 2.0);
  CHECK(parsed.options->bus_fault_end_s == 3.5);
  CHECK(parse_sim_options({"--scenario", "a", "--error-frames", "warning,0,1"}).options->bus_fault ==
        BusFault::warning);
  CHECK(parse_sim_options({"--scenario", "a", "--error-frames", "passive,0,1"}).options->bus_fault ==
        BusFault::passive);
  CHECK(refused({"--scenario", "a", "--error-frames", "busoff,2,3"}, "--error-frames", "busoff,2,3"));
  CHECK(refused({"--scenario", "a", "--error-frames", "passive,3,2"}, "--error-frames", "passive,3,2"));
  CHECK(refused({"--scenario", "a", "--error-frames", "passive"}, "--error-frames", "passive"));
  CHECK(parse_sim_options({"--scenario", "a", "--tcp", "--error-frames", "passive,1,2"}).error ==
        "--error-frames needs CAN: TCP has no error frames");
}

TEST_CASE("sdh-sim options put the tactile stream on a pseudo-terminal") {
  const ParsedOptions parsed = parse_sim_options({"--scenario", "a", "--tcp", "--tactile-pty", "/tmp/t"});
  REQUIRE(parsed.options);
  CHECK(parsed.options->transport == Transport::tcp);
  CHECK(parsed.options->tactile_pty_path == "/tmp/t");
  CHECK(parse_sim_options({"--scenario", "a"}).options->tactile_pty_path.empty());
  CHECK(refused({"--scenario", "a", "--tactile-pty", ""}, "--tactile-pty", ""));
  CHECK(parsed.options->joints_pty_path.empty());
}

TEST_CASE("sdh-sim options put the SDH2 stream on a pseudo-terminal, apart from the tactile one") {
  const ParsedOptions parsed =
      parse_sim_options({"--scenario", "a", "--tcp", "--joints-pty", "/tmp/j", "--tactile-pty", "/tmp/t"});
  REQUIRE(parsed.options);
  CHECK(parsed.options->joints_pty_path == "/tmp/j");
  CHECK(parsed.options->tactile_pty_path == "/tmp/t");
  const ParsedOptions alone = parse_sim_options({"--scenario", "a", "--joints-pty", "/tmp/j"});
  REQUIRE(alone.options);
  CHECK(alone.options->joints_pty_path == "/tmp/j");
  CHECK(alone.options->tactile_pty_path.empty());
  CHECK(refused({"--scenario", "a", "--joints-pty", ""}, "--joints-pty", ""));
  CHECK(parse_sim_options({"--scenario", "a", "--joints-pty", "/tmp/x", "--tactile-pty", "/tmp/x"}).error ==
        "--joints-pty and --tactile-pty need two paths, not both /tmp/x");
}

TEST_CASE("sdh-sim options refuse what cannot be run") {
  CHECK(parse_sim_options({}).error == "--scenario is required");
  CHECK(parse_sim_options({"--scenario"}).error.rfind("--scenario: ", 0) == 0);
  // CLI11 2.1 lists the words it did not expect last first.
  CHECK(parse_sim_options({"--scenario", "a", "--bogus", "1"}).error ==
        "The following arguments were not expected: 1 --bogus");
  // An unknown option alone is named as unknown, not as a missing --scenario.
  CHECK(parse_sim_options({"--bogus"}).error == "The following argument was not expected: --bogus");
  CHECK(parse_sim_options({"--scenario", "a", "--bogus"}).error == "The following argument was not expected: --bogus");
  CHECK(parse_sim_options({"--scenario", "a", "--seconds"}).error.rfind("--seconds: ", 0) == 0);
  // Ranges as a person writes them, not with six decimals or the 309 digits of the largest double.
  CHECK(parse_sim_options({"--scenario", "a", "--drop-rate", "2"}).error ==
        "--drop-rate: '2' is not a number in [0, 1]");
  CHECK(parse_sim_options({"--scenario", "a", "--seconds", "-1"}).error == "--seconds: '-1' is not a number >= 0");
  CHECK(parse_sim_options({"--scenario", "a", "--delay-ms", "0"}).error ==
        "--delay-ms: '0' is not a number in (0, 10000]");
  CHECK(parse_sim_options({"--scenario", "a", "--sdh2-port", "x"}).error ==
        "--sdh2-port: 'x' is not a number in [0, 65535]");
  CHECK(refused({"--scenario", "a", "--sdh2-port", "70000"}, "--sdh2-port", "70000"));
  CHECK(refused({"--scenario", "a", "--seconds", "-1"}, "--seconds", "-1"));
  CHECK(refused({"--scenario", "a", "--drop-rate", "2"}, "--drop-rate", "2"));
  CHECK(refused({"--scenario", "a", "--silence", "8,5"}, "--silence", "8,5"));
  CHECK(refused({"--scenario", "a", "--silence", "5"}, "--silence", "5"));
  CHECK(refused({"--scenario", "a", "--delay-ms", "0"}, "--delay-ms", "0"));
  CHECK(refused({"--scenario", "a", "--tactile-boot-s", "-1"}, "--tactile-boot-s", "-1"));
  CHECK(refused({"--scenario", "a", "--tactile-boot-s", "8000"}, "--tactile-boot-s", "8000"));
  CHECK(refused({"--scenario", "a", "--tactile-dropout", "4,4"}, "--tactile-dropout", "4,4"));
  CHECK(refused({"--scenario", "a", "--tactile-dropout", "-1,2"}, "--tactile-dropout", "-1,2"));
  CHECK(refused({"--scenario", "a", "--tactile-dropout", "1,2x"}, "--tactile-dropout", "1,2x"));
  CHECK(refused({"--scenario", "a", "--tactile-drop-rate", "1.5"}, "--tactile-drop-rate", "1.5"));
  CHECK(refused({"--scenario", "a", "--base-deg", "95"}, "--base-deg", "95"));
  CHECK(refused({"--scenario", "a", "--truth-socket", ""}, "--truth-socket", ""));
  CHECK(parse_sim_options({"--scenario", "a", "--tcp", "--interface", "can0"}).error ==
        "--interface and --tcp exclude each other");
  const ParsedOptions help = parse_sim_options({"--help"});
  CHECK_FALSE(help.options);
  CHECK(help.error.empty());
  CHECK_FALSE(help.version);
  const ParsedOptions version = parse_sim_options({"--version"});
  CHECK_FALSE(version.options);
  CHECK(version.error.empty());
  CHECK(version.version);
}
