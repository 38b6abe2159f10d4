// SPDX-License-Identifier: Apache-2.0
#include "sdh/sim/sim_options.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <string_view>
#include <utility>

namespace sdh::sim {

const char* const kSimUsage =
    "usage: sdh-sim --scenario FILE [--interface IFACE | --tcp] [--sdh2-port N] [--tactile-port N]\n"
    "               [--tactile-pty PATH] [--joints-pty PATH]\n"
    "               [--truth FILE] [--truth-socket PATH] [--truth-rate HZ] [--seconds N]\n"
    "               [--drop-rate P] [--duplicate-rate P] [--corrupt-rate P] [--delay-rate P]\n"
    "               [--delay-ms MS] [--rates-paused] [--silence START,END] [--fault-seed N]\n"
    "               [--tactile-boot-s S] [--tactile-dropout START,END] [--tactile-drop-rate P]\n"
    "               [--error-frames warning|passive|bus-off,START,END] [--unpowered] [--base-deg DEG]\n"
    "               [--pad-scale FINGER=FACTOR] [--pad-load FINGER=NEWTONS]\n"
    "       sdh-sim --help | --version\n"
    "  Emulates an SDH2 with its DSACON32m: MuJoCo physics at 1 kHz on the wall clock, the SDH2\n"
    "  stream on CAN 0x02A/0x02B and the tactile stream on 0x02C/0x02D of IFACE (default vcan0),\n"
    "  or with --tcp on 127.0.0.1 ports 2323 and 13000 (port 0: a free one, printed at start-up).\n"
    "  Over TCP each SDH2 client's session is reported when it ends (requests, moves, and how far\n"
    "  each axis moved), so that client programs run one after the other can be told apart.\n"
    "  --tactile-pty puts the tactile stream on a pseudo-terminal instead, as a real hand's RS-232:\n"
    "  a symbolic link at PATH to its slave (printed at start-up, removed at exit). --joints-pty\n"
    "  does the same for the SDH2 stream, whose binary messages then carry the CRC16 of RS-232.\n"
    "  --truth writes ground truth as JSON lines to FILE, --truth-socket streams them to every\n"
    "  reader of a Unix stream socket at PATH (a reader that falls behind loses whole lines).\n"
    "  --seconds 0 (the default) runs until SIGINT or SIGTERM. Rates are per byte, 0-1; a delayed\n"
    "  byte stalls its stream for --delay-ms (default 50); --silence makes both links carry nothing\n"
    "  from START to END seconds after the start. The tactile controller ignores commands for\n"
    "  --tactile-boot-s after power-up (default 8, as a real DSACON32m; 0 for none). It pushes no\n"
    "  frames from START to END seconds after the start with --tactile-dropout, and leaves out\n"
    "  each pushed frame with probability P with --tactile-drop-rate. On CAN, --error-frames writes\n"
    "  the error frames of a bus going error warning, error passive or bus-off at START (through\n"
    "  the states on the way) and recovering at END; the links themselves keep working.\n"
    "  --unpowered starts with every axis unpowered and --base-deg with the base rotation at DEG\n"
    "  (0-90, default 90: fingers opposed), as a hand just switched on may be.\n"
    "  --pad-scale makes finger FINGER's fingertip pad (0 or 2) read FACTOR (0.1-10) times what it\n"
    "  carries, a pad off its nominal scale; --pad-load lays a known weight of NEWTONS (0-30) on\n"
    "  it, as a lab calibrating the pad does (both may be given once for each pad).\n"
    "  While it runs, SIGUSR1 silences both links until the next SIGUSR1 (the hand stops\n"
    "  answering), SIGUSR2 stops the tactile frames until the next SIGUSR2 (a dropout), and\n"
    "  SIGRTMIN switches the per-byte faults of the rates off or on (on at first, off with\n"
    "  --rates-paused), and SIGRTMIN+1 unplugs the pseudo-terminals (closes them and removes the\n"
    "  links, as USB-serial adapters pulled out) until the next SIGRTMIN+1 plugs new ones in.\n";

namespace {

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

template <class Unsigned>
bool parse_unsigned(std::string_view text, Unsigned& out) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc{} && end == text.data() + text.size();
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

ParsedOptions failure(std::string message) { return {std::nullopt, std::move(message)}; }

/// The options that take a value, so that an unknown one is named as such rather than as one
/// missing its value.
constexpr std::array<std::string_view, 24> kValueOptions{
    "--scenario",       "--interface",     "--sdh2-port",      "--tactile-port",  "--tactile-pty",
    "--joints-pty",     "--truth",         "--truth-socket",   "--truth-rate",    "--seconds",
    "--drop-rate",      "--duplicate-rate", "--corrupt-rate",  "--delay-rate",    "--delay-ms",
    "--silence",        "--fault-seed",    "--tactile-boot-s", "--tactile-dropout", "--tactile-drop-rate",
    "--error-frames",   "--base-deg",      "--pad-scale",      "--pad-load"};

}  // namespace

ParsedOptions parse_sim_options(const std::vector<std::string>& args) {
  SimOptions o;
  bool interface_given = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& flag = args[i];
    if (flag == "--help" || flag == "-h") return {std::nullopt, ""};
    if (flag == "--version") return {std::nullopt, "", true};
    if (flag == "--tcp") {
      o.transport = Transport::tcp;
      continue;
    }
    if (flag == "--rates-paused") {
      o.rates_paused = true;
      continue;
    }
    if (flag == "--unpowered") {
      o.unpowered = true;
      continue;
    }
    if (std::find(kValueOptions.begin(), kValueOptions.end(), flag) == kValueOptions.end()) {
      return failure("unknown option " + flag);
    }
    if (i + 1 >= args.size()) return failure(flag + " needs a value");
    const std::string& value = args[++i];
    const auto bad = [&] { return failure("bad value for " + flag + ": '" + value + "'"); };
    if (flag == "--scenario") {
      o.scenario_path = value;
    } else if (flag == "--interface") {
      o.interface = value;
      interface_given = true;
    } else if (flag == "--sdh2-port") {
      if (!parse_unsigned(value, o.sdh2_port)) return bad();
    } else if (flag == "--tactile-port") {
      if (!parse_unsigned(value, o.tactile_port)) return bad();
    } else if (flag == "--tactile-pty") {
      if (value.empty()) return bad();
      o.tactile_pty_path = value;
    } else if (flag == "--joints-pty") {
      if (value.empty()) return bad();
      o.joints_pty_path = value;
    } else if (flag == "--truth") {
      o.truth_path = value;
    } else if (flag == "--truth-socket") {
      if (value.empty()) return bad();
      o.truth_socket_path = value;
    } else if (flag == "--truth-rate") {
      if (!parse_double(value, o.truth_rate_hz) || o.truth_rate_hz <= 0.0 || o.truth_rate_hz > 1000.0) return bad();
    } else if (flag == "--seconds") {
      if (!parse_double(value, o.seconds) || o.seconds < 0.0) return bad();
    } else if (flag == "--drop-rate") {
      if (!parse_double(value, o.drop_rate) || o.drop_rate < 0.0 || o.drop_rate > 1.0) return bad();
    } else if (flag == "--corrupt-rate") {
      if (!parse_double(value, o.corrupt_rate) || o.corrupt_rate < 0.0 || o.corrupt_rate > 1.0) return bad();
    } else if (flag == "--duplicate-rate") {
      if (!parse_double(value, o.duplicate_rate) || o.duplicate_rate < 0.0 || o.duplicate_rate > 1.0) return bad();
    } else if (flag == "--delay-rate") {
      if (!parse_double(value, o.delay_rate) || o.delay_rate < 0.0 || o.delay_rate > 1.0) return bad();
    } else if (flag == "--delay-ms") {
      double ms = 0.0;
      if (!parse_double(value, ms) || ms <= 0.0 || ms > 10'000.0) return bad();
      o.delay_s = ms / 1000.0;
    } else if (flag == "--silence") {
      if (!parse_window(value, o.silence_start_s, o.silence_end_s)) return bad();
    } else if (flag == "--tactile-dropout") {
      if (!parse_window(value, o.tactile_dropout_start_s, o.tactile_dropout_end_s)) return bad();
    } else if (flag == "--tactile-drop-rate") {
      if (!parse_double_in(value, 0.0, 1.0, o.tactile_drop_rate)) return bad();
    } else if (flag == "--tactile-boot-s") {
      // Up to a minute: longer is surely a unit mistake (milliseconds).
      if (!parse_double_in(value, 0.0, 60.0, o.tactile_boot_s)) return bad();
    } else if (flag == "--error-frames") {
      // STATE,START,END
      const auto comma = value.find(',');
      if (comma == std::string::npos || !parse_bus_fault(std::string_view(value).substr(0, comma), o.bus_fault) ||
          !parse_window(std::string_view(value).substr(comma + 1), o.bus_fault_start_s, o.bus_fault_end_s)) {
        return bad();
      }
    } else if (flag == "--base-deg") {
      if (!parse_double_in(value, 0.0, 90.0, o.base_deg)) return bad();  // the SDH2's base range
    } else if (flag == "--pad-scale") {
      if (!parse_pad_value(value, 0.1, 10.0, o.pad_scale)) return bad();
    } else if (flag == "--pad-load") {
      if (!parse_pad_value(value, 0.0, 30.0, o.pad_load_n)) return bad();
    } else if (flag == "--fault-seed") {
      if (!parse_unsigned(value, o.fault_seed)) return bad();
    } else {
      return failure("unknown option " + flag);
    }
  }
  if (o.scenario_path.empty()) return failure("--scenario is required");
  if (interface_given && o.transport == Transport::tcp) return failure("--interface and --tcp exclude each other");
  if (!o.joints_pty_path.empty() && o.joints_pty_path == o.tactile_pty_path) {
    return failure("--joints-pty and --tactile-pty need two paths, not both " + o.joints_pty_path);
  }
  if (o.bus_fault != BusFault::none && o.transport == Transport::tcp) {
    return failure("--error-frames needs CAN: TCP has no error frames");
  }

  return {o, ""};
}

}  // namespace sdh::sim
