// SPDX-License-Identifier: Apache-2.0
#include "client_options.hpp"

#include "exit_status.hpp"
#include "unix_connection.hpp"

#include "sdh/cli/checks.hpp"
#include "sdh/version.hpp"

#include <CLI/CLI.hpp>

#include <sstream>

namespace sdh::client {

namespace {

constexpr const char* kFooter = R"(
Without a command (or with ui) sdh-teleop shows the hand full-screen and takes keys:
  c close   o open   a or left ccw   d or right cw   s or space stop   x clear   q quit

Exit statuses:
  0  done (watch, record: stopped by SIGINT or SIGTERM, or record --seconds reached)
  1  the daemon answered err; its message is on stderr
  2  usage error
  3  cannot connect to the socket (missing, refused, no permission)
  4  the connection was lost before the reply, or while watching or recording
  5  no reply within --timeout, or a reply the protocol does not have
  6  record: the CSV file cannot be written
  7  calibrate: the readings give no scale (the reason is on stderr))";

}  // namespace

ParsedOptions parse_client_options(const std::vector<std::string>& args, const char* socket_from_env) {
  ClientOptions o;
  o.socket_path = socket_from_env != nullptr && *socket_from_env != '\0' ? socket_from_env : kDefaultSocketPath;

  CLI::App app{
      "The operator's client of sdh-teleopd: one command for a script, the telemetry as JSON lines or "
      "CSV, or the interactive view.",
      "sdh-teleop"};
  app.add_option(
      "--socket", o.socket_path,
      std::string("the daemon's command socket (default: $SDH_TELEOP_SOCKET, else ") + kDefaultSocketPath + ")");
  app.add_option("--timeout", o.timeout_s, "seconds to wait for a reply (default 5)")
      ->type_name("S")
      ->check(sdh::cli::above(0));
  app.set_version_flag("--version", std::string("sdh-teleop ") + kVersion, "print the version and exit");
  app.require_subcommand(0, 1);
  app.fallthrough();  // --socket and --timeout after the command too
  app.footer(kFooter);

  struct Plain {
    Verb verb;
    const char* description;
  };
  for (const Plain& p :
       {Plain{Verb::close, "close the fingers on the object"}, Plain{Verb::open, "open the fingers"},
        Plain{Verb::stop, "drop the turn steps still waiting"},
        Plain{Verb::clear, "clear latched faults whose cause is gone"},
        Plain{Verb::dump, "write the flight recorder's last seconds to a file on the daemon's side; prints its path"},
        Plain{Verb::help, "the daemon's list of commands"}}) {
    app.add_subcommand(to_string(p.verb), p.description);
  }
  int cw_steps = 1;
  int ccw_steps = 1;
  const std::string steps_help = "turn steps, 1-" + std::to_string(kMaxStepsPerTurnCommand) + " (default 1)";
  app.add_subcommand("cw", "turn clockwise by N steps of the daemon's step angle (orientation decreases)")
      ->add_option("N", cw_steps, steps_help)
      ->check(sdh::cli::range(1, kMaxStepsPerTurnCommand));
  app.add_subcommand("ccw", "turn counter-clockwise by N steps (orientation increases)")
      ->add_option("N", ccw_steps, steps_help)
      ->check(sdh::cli::range(1, kMaxStepsPerTurnCommand));
  bool status_json = false;
  app.add_subcommand("status", "one line of key=value, or with --json the full record")
      ->add_flag("--json", status_json, "the watch record with the loop's figures and counters, as JSON");
  app.add_subcommand("watch", "print the telemetry JSON lines until interrupted or the daemon goes away");
  double seconds = 0.0;
  CLI::App* record = app.add_subcommand("record", "write the telemetry to a CSV file until interrupted");
  record->add_option("FILE", o.record_path, "the CSV file (replaced)")->required();
  CLI::Option* seconds_option =
      record->add_option("--seconds", seconds, "stop after this many seconds of the daemon's time")
          ->type_name("S")
          ->check(sdh::cli::above(0));
  app.add_subcommand("ui", "the full-screen view (the default)");
  CLI::App* calibrate = app.add_subcommand(
      "calibrate",
      "a fingertip pad's force scale from a known weight resting on it: the hand laid with the pad facing up, "
      "nothing grasped; prints the pad_scale line for the configuration");
  calibrate->add_option("--pad", o.calibration.finger, "the SDH2 finger whose fingertip pad carries the weight: 0 or 2")
      ->required()
      ->check(CLI::IsMember({0, 2}));
  calibrate->add_option("--mass-g", o.calibration.mass_g, "the weight's mass in grams (10-2000)")
      ->required()
      ->type_name("G")
      ->check(sdh::cli::range(10, 2000));
  calibrate->add_option("--seconds", o.calibration.seconds, "seconds of readings to average (1-60, default 5)")
      ->type_name("S")
      ->check(sdh::cli::range(1, 60));

  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them last first
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    std::ostringstream out;
    std::ostringstream err;
    const int status = app.exit(e, out, err);
    if (status == 0) return {std::nullopt, kExitOk, out.str()};
    return {std::nullopt, kExitUsage, "sdh-teleop: " + err.str()};
  }

  const std::vector<CLI::App*> chosen = app.get_subcommands();
  const std::string name = chosen.empty() ? "ui" : chosen.front()->get_name();
  if (name == "ui") {
    o.mode = Mode::interactive;
  } else if (name == "calibrate") {
    o.mode = Mode::calibrate;
    o.request = {Verb::watch};
  } else if (name == "watch" || name == "record") {
    o.mode = name == "watch" ? Mode::watch : Mode::record;
    o.request = {Verb::watch};
    if (seconds_option->count() > 0) o.record_seconds = seconds;
  } else {
    o.mode = Mode::command;
    for (const Verb verb : {Verb::close, Verb::open, Verb::cw, Verb::ccw, Verb::stop, Verb::status, Verb::clear,
                            Verb::help, Verb::dump}) {
      if (name == to_string(verb)) o.request.verb = verb;
    }
    o.request.steps = o.request.verb == Verb::cw ? cw_steps : o.request.verb == Verb::ccw ? ccw_steps : 1;
    o.request.json = o.request.verb == Verb::status && status_json;
  }
  return {o, kExitOk, ""};
}

}  // namespace sdh::client
