// SPDX-License-Identifier: Apache-2.0
#include "sdh/sim/sim_options.hpp"

#include "sdh/cli/checks.hpp"
#include "sdh/version.hpp"

#include <CLI/CLI.hpp>

#include <array>
#include <charconv>
#include <cmath>
#include <string_view>
#include <utility>

namespace sdh::sim {

namespace {

/// What --help says after the options: how the emulator behaves, and its exit statuses.
constexpr const char* kFooter =
    "Emulates an SDH2 with its DSACON32m: MuJoCo physics at 1 kHz on the wall clock, the SDH2\n"
    "stream on CAN 0x02A/0x02B and the tactile stream on 0x02C/0x02D of IFACE (default vcan0),\n"
    "or with --tcp on 127.0.0.1 ports 2323 and 13000 (port 0: a free one, printed at start-up).\n"
    "Over TCP each SDH2 client's session is reported when it ends (requests, moves, and how far\n"
    "each axis moved), so that client programs run one after the other can be told apart.\n"
    "--tactile-pty puts the tactile stream on a pseudo-terminal instead, as a real hand's RS-232:\n"
    "a symbolic link at PATH to its slave (printed at start-up, removed at exit). --joints-pty\n"
    "does the same for the SDH2 stream, whose binary messages then carry the CRC16 of RS-232.\n"
    "--truth writes ground truth as JSON lines to FILE, --truth-socket streams them to every\n"
    "reader of a Unix stream socket at PATH (a reader that falls behind loses whole lines).\n"
    "--seconds 0 (the default) runs until SIGINT or SIGTERM. Rates are per byte, 0-1; a delayed\n"
    "byte stalls its stream for --delay-ms (default 50); --silence makes both links carry nothing\n"
    "from START to END seconds after the start. The tactile controller ignores commands for\n"
    "--tactile-boot-s after power-up (default 8, as a real DSACON32m; 0 for none). It pushes no\n"
    "frames from START to END seconds after the start with --tactile-dropout, and leaves out\n"
    "each pushed frame with probability P with --tactile-drop-rate. On CAN, --error-frames writes\n"
    "the error frames of a bus going error warning, error passive or bus-off at START (through\n"
    "the states on the way) and recovering at END; the links themselves keep working.\n"
    "--unpowered starts with every axis unpowered and --base-deg with the base rotation at DEG\n"
    "(0-90, default 90: fingers opposed), as a hand just switched on may be.\n"
    "--pad-scale makes finger FINGER's fingertip pad (0 or 2) read FACTOR (0.1-10) times what it\n"
    "carries, a pad off its nominal scale; --pad-load lays a known weight of NEWTONS (0-30) on\n"
    "it, as a lab calibrating the pad does (both may be given once for each pad).\n"
    "While it runs, SIGUSR1 silences both links until the next SIGUSR1 (the hand stops\n"
    "answering), SIGUSR2 stops the tactile frames until the next SIGUSR2 (a dropout), and\n"
    "SIGRTMIN switches the per-byte faults of the rates off or on (on at first, off with\n"
    "--rates-paused), and SIGRTMIN+1 unplugs the pseudo-terminals (closes them and removes the\n"
    "links, as USB-serial adapters pulled out) until the next SIGRTMIN+1 plugs new ones in.\n"
    "\n"
    "Exit status: 0 when the emulation ran to --seconds or was ended by SIGINT or SIGTERM (and\n"
    "for --help and --version), 1 when the scenario could not be loaded or a link,\n"
    "pseudo-terminal or truth output could not be opened (the message says which and why), 2 for\n"
    "a bad command line.";

bool parse_double(std::string_view text, double& out) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc{} && end == text.data() + text.size() && std::isfinite(out);
}

/// A number within [min, max], for the options that bound their own range.
bool parse_double_in(std::string_view text, double min, double max, double& out) {
  return parse_double(text, out) && out >= min && out <= max;
}

/// START,END in seconds after the start, END after START.
bool parse_window(std::string_view text, double& start_s, double& end_s) {
  const auto comma = text.find(',');
  return comma != std::string_view::npos && parse_double(text.substr(0, comma), start_s) &&
         parse_double(text.substr(comma + 1), end_s) && start_s >= 0.0 && end_s > start_s;
}

/// warning, passive or bus-off.
bool parse_bus_fault(std::string_view text, BusFault& out) {
  constexpr std::pair<std::string_view, BusFault> kNames[] = {
      {"warning", BusFault::warning}, {"passive", BusFault::passive}, {"bus-off", BusFault::bus_off}};
  for (const auto& [name, fault] : kNames) {
    if (text == name) {
      out = fault;
      return true;
    }
  }
  return false;
}

/// FINGER=VALUE for a fingertip pad the daemon reads: SDH2 finger 0 or 2 (index 0 or 1), VALUE
/// within [min, max].
bool parse_pad_value(std::string_view text, double min, double max, std::array<double, 2>& out) {
  const auto equals = text.find('=');
  if (equals == std::string_view::npos) return false;
  const std::string_view finger = text.substr(0, equals);
  double value = 0.0;
  if ((finger != "0" && finger != "2") || !parse_double_in(text.substr(equals + 1), min, max, value)) return false;
  out[finger == "0" ? 0 : 1] = value;
  return true;
}

ParsedOptions failure(std::string message) { return {std::nullopt, std::move(message), false, ""}; }

/// A check from a parser of the value's own syntax: the value, and `what` it should have been.
template <class Parse>
CLI::Validator syntax(const char* what, Parse parse) {
  return CLI::Validator(
      [what, parse](std::string& input) { return parse(input) ? std::string{} : "'" + input + "' is not " + what; },
      "");  // the option's own description says it
}

CLI::Validator not_empty() {
  return syntax("a path", [](const std::string& text) { return !text.empty(); });
}

}  // namespace

ParsedOptions parse_sim_options(const std::vector<std::string>& args) {
  SimOptions o;
  double delay_ms = o.delay_s * 1000.0;
  std::string silence, tactile_dropout, error_frames;
  std::vector<std::string> pad_scales, pad_loads;

  CLI::App app{"An emulated Schunk Dexterous Hand 2 with its DSACON32m tactile controller.", "sdh-sim"};
  // As the hand-written parser did: an option given twice takes its last value.
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.get_formatter()->column_width(36);
  app.set_version_flag("--version", std::string("sdh-sim ") + sdh::kVersion, "print the version and exit");
  // Checked after parsing rather than by CLI11, which would name a missing --scenario before an
  // unknown option.
  app.add_option("--scenario", o.scenario_path, "the scenario to emulate (required)")->type_name("FILE");
  CLI::Option* interface =
      app.add_option("--interface", o.interface, "the CAN interface (default vcan0)")->type_name("IFACE");
  bool tcp = false;
  app.add_flag("--tcp", tcp, "serve both streams on TCP, on 127.0.0.1, not on CAN");
  app.add_option("--sdh2-port", o.sdh2_port, "the SDH2 stream's TCP port (default 2323; 0: a free one)")
      ->type_name("N")
      ->check(sdh::cli::range(0, 65535));
  app.add_option("--tactile-port", o.tactile_port, "the tactile stream's TCP port (default 13000; 0: a free one)")
      ->type_name("N")
      ->check(sdh::cli::range(0, 65535));
  app.add_option("--tactile-pty", o.tactile_pty_path, "the tactile stream on a pseudo-terminal, linked at PATH")
      ->type_name("PATH")
      ->check(not_empty());
  app.add_option("--joints-pty", o.joints_pty_path, "the SDH2 stream on a pseudo-terminal, linked at PATH")
      ->type_name("PATH")
      ->check(not_empty());
  app.add_option("--truth", o.truth_path, "write the ground truth as JSON lines to FILE")->type_name("FILE");
  app.add_option("--truth-socket", o.truth_socket_path, "stream the ground truth on a Unix socket at PATH")
      ->type_name("PATH")
      ->check(not_empty());
  app.add_option("--truth-rate", o.truth_rate_hz, "ground truth lines per second (default 50)")
      ->type_name("HZ")
      ->check(sdh::cli::above(0, 1000));
  app.add_option("--seconds", o.seconds, "run this long (default 0: until SIGINT or SIGTERM)")
      ->type_name("N")
      ->check(sdh::cli::at_least(0));
  for (auto [name, rate] : {std::pair{"--drop-rate", &o.drop_rate}, std::pair{"--duplicate-rate", &o.duplicate_rate},
                            std::pair{"--corrupt-rate", &o.corrupt_rate}, std::pair{"--delay-rate", &o.delay_rate}}) {
    app.add_option(name, *rate, "the probability of each byte being so faulted (default 0)")
        ->type_name("P")
        ->check(sdh::cli::range(0, 1));
  }
  // Up to ten seconds: longer is surely a unit mistake (seconds).
  app.add_option("--delay-ms", delay_ms, "how long a delayed byte stalls its stream (default 50)")
      ->type_name("MS")
      ->check(sdh::cli::above(0, 10'000));
  app.add_flag("--rates-paused", o.rates_paused, "start with the rates' faults off (SIGRTMIN switches them)");
  app.add_option("--silence", silence, "both links carry nothing from START to END seconds after the start")
      ->type_name("START,END")
      ->check(syntax("START,END in seconds, 0 <= START < END", [](const std::string& text) {
        double start_s = 0.0, end_s = 0.0;
        return parse_window(text, start_s, end_s);
      }));
  app.add_option("--fault-seed", o.fault_seed, "the seed of the faults' random numbers (default 1)")->type_name("N");
  // Up to a minute: longer is surely a unit mistake (milliseconds).
  app.add_option("--tactile-boot-s", o.tactile_boot_s, "the tactile controller's boot time (default 8)")
      ->type_name("S")
      ->check(sdh::cli::range(0, 60));
  app.add_option("--tactile-dropout", tactile_dropout, "no tactile frames from START to END seconds after the start")
      ->type_name("START,END")
      ->check(syntax("START,END in seconds, 0 <= START < END", [](const std::string& text) {
        double start_s = 0.0, end_s = 0.0;
        return parse_window(text, start_s, end_s);
      }));
  app.add_option("--tactile-drop-rate", o.tactile_drop_rate, "the probability of each tactile frame left out")
      ->type_name("P")
      ->check(sdh::cli::range(0, 1));
  app.add_option("--error-frames", error_frames, "CAN error frames: the bus in STATE from START to END")
      ->type_name("STATE,START,END")
      ->check(syntax("warning|passive|bus-off,START,END with 0 <= START < END", [](const std::string& text) {
        const auto comma = text.find(',');
        BusFault fault = BusFault::none;
        double start_s = 0.0, end_s = 0.0;
        return comma != std::string::npos && parse_bus_fault(std::string_view(text).substr(0, comma), fault) &&
               parse_window(std::string_view(text).substr(comma + 1), start_s, end_s);
      }));
  app.add_flag("--unpowered", o.unpowered, "start with every axis unpowered");
  app.add_option("--base-deg", o.base_deg, "the base rotation at the start (default 90: fingers opposed)")
      ->type_name("DEG")
      ->check(sdh::cli::range(0, 90));  // the SDH2's base range
  app.add_option("--pad-scale", pad_scales, "finger 0's or 2's fingertip pad reads FACTOR times its load")
      ->type_name("FINGER=FACTOR")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->check(syntax("FINGER=FACTOR with FINGER 0 or 2 and FACTOR in [0.1, 10]", [](const std::string& text) {
        std::array<double, 2> scratch{};
        return parse_pad_value(text, 0.1, 10.0, scratch);
      }));
  app.add_option("--pad-load", pad_loads, "a weight of NEWTONS on finger 0's or 2's fingertip pad")
      ->type_name("FINGER=NEWTONS")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->check(syntax("FINGER=NEWTONS with FINGER 0 or 2 and NEWTONS in [0, 30]", [](const std::string& text) {
        std::array<double, 2> scratch{};
        return parse_pad_value(text, 0.0, 30.0, scratch);
      }));
  app.footer(kFooter);

  std::vector<const char*> argv{"sdh-sim"};
  for (const std::string& arg : args) argv.push_back(arg.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::CallForHelp&) {
    return {std::nullopt, "", false, app.help()};
  } catch (const CLI::CallForVersion&) {
    return {std::nullopt, "", true, ""};
  } catch (const CLI::ParseError& e) {
    return failure(e.what());
  }

  if (o.scenario_path.empty()) return failure("--scenario is required");
  if (tcp) o.transport = Transport::tcp;
  if (interface->count() > 0 && o.transport == Transport::tcp) {
    return failure("--interface and --tcp exclude each other");
  }
  if (!o.joints_pty_path.empty() && o.joints_pty_path == o.tactile_pty_path) {
    return failure("--joints-pty and --tactile-pty need two paths, not both " + o.joints_pty_path);
  }
  // The values below were checked by CLI11 already; these parse them into the options.
  o.delay_s = delay_ms / 1000.0;
  if (!silence.empty()) parse_window(silence, o.silence_start_s, o.silence_end_s);
  if (!tactile_dropout.empty()) parse_window(tactile_dropout, o.tactile_dropout_start_s, o.tactile_dropout_end_s);
  if (!error_frames.empty()) {
    const auto comma = error_frames.find(',');
    parse_bus_fault(std::string_view(error_frames).substr(0, comma), o.bus_fault);
    parse_window(std::string_view(error_frames).substr(comma + 1), o.bus_fault_start_s, o.bus_fault_end_s);
  }
  for (const std::string& value : pad_scales) parse_pad_value(value, 0.1, 10.0, o.pad_scale);
  for (const std::string& value : pad_loads) parse_pad_value(value, 0.0, 30.0, o.pad_load_n);
  if (o.bus_fault != BusFault::none && o.transport == Transport::tcp) {
    return failure("--error-frames needs CAN: TCP has no error frames");
  }

  return {o, "", false, ""};
}

}  // namespace sdh::sim
