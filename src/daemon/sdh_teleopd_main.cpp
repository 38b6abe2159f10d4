// SPDX-License-Identifier: Apache-2.0
// sdh-teleopd: the service on the hand's control PC. Start-up (configuration, command socket,
// hand links, real-time thread) and the non-real-time main loop: the command socket, systemd's
// notifications and watchdog, and the log of what the control thread reports.
//
//   sdh-teleopd [--config FILE] [--check-config] | --help | --version
//
// Exit status: 0 after SIGTERM or SIGINT, 1 when something at start-up fails (the log says what),
// 2 for a bad command line or configuration (every problem listed, with its place in the file).
#include "bitrate_check.hpp"
#include "command_server.hpp"
#include "config.hpp"
#include "control_thread.hpp"
#include "control_tick.hpp"
#include "dump_writer.hpp"
#include "hand_transport.hpp"
#include "journal_log.hpp"
#include "listen_socket.hpp"
#include "service_notifier.hpp"
#include "socket_settings.hpp"
#include "telemetry_log.hpp"
#include "watchdog_gate.hpp"

#include "sdh/cli/parse.hpp"
#include "sdh/rt/periodic_loop.hpp"
#include "sdh/version.hpp"

#include <CLI/CLI.hpp>

#include <signal.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace {

using namespace sdh;
using namespace sdh::daemon;

constexpr const char* kDefaultConfig = "/etc/sdh-teleop/sdh-teleopd.toml";
/// How long the loop that opens the links sleeps at most: the socket's latency meanwhile.
constexpr int kPollMs = 5;
/// A missing interface or unresolvable host is tried again this often.
constexpr double kLinkRetry_s = 2.0;
/// A link not up for this long is reported (the DSACON32m alone boots in about 8 s).
constexpr double kSilentLinkReport_s = 15.0;
/// Replies with a bad CRC16 (RS-232), and joint readings and tactile frames not believed, are
/// logged at most this often, with how many came since.
constexpr double kCrcReport_s = 5.0;

struct Arguments {
  std::string config_path = kDefaultConfig;
  bool check_only = false;
};

/// The arguments, or none after --help or --version (printed to stdout, status 0 in `status`) or
/// a usage error (printed to stderr with what was wrong, status 2).
std::optional<Arguments> parse_arguments(int argc, char** argv, int& status) {
  Arguments a;
  CLI::App app{
      "The SDH2 teleoperation daemon: the hand's links, the manipulation core at a fixed rate, and the "
      "command socket for sdh-teleop.",
      "sdh-teleopd"};
  app.add_option("--config", a.config_path, std::string("the configuration (default ") + kDefaultConfig + ")")
      ->type_name("FILE");
  app.add_flag("--check-config", a.check_only, "check the configuration, print what is wrong, and exit");
  app.footer(
      "Exit status: 0 after SIGTERM or SIGINT, 1 when something at start-up fails (the log says what), 2 for a bad "
      "command line or configuration (every problem listed, with its place in the file).");
  app.set_version_flag("--version", std::string("sdh-teleopd ") + sdh::kVersion, "print the version and exit");
  if (const std::optional<int> exit_status = sdh::cli::parse_or_exit_status(app, argc, argv, "sdh-teleopd")) {
    status = *exit_status;
    return std::nullopt;
  }
  return a;
}

double now_s() { return static_cast<double>(rt::monotonic_ns()) * 1e-9; }

/// The wall clock, for the flight recorder's file names.
double unix_s() { return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count(); }

/// SIGTERM and SIGINT arrive on a descriptor the main loop reads, never in a handler.
int signal_descriptor() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);  // before any thread starts, so all inherit it
  // A log line to a stderr whose reader has gone (`2>&1 | tee` and tee killed) must fail with
  // EPIPE, not kill the daemon holding an object. Sockets are written with MSG_NOSIGNAL anyway.
  signal(SIGPIPE, SIG_IGN);
  return signalfd(-1, &set, SFD_NONBLOCK | SFD_CLOEXEC);
}

bool stop_requested(int signal_fd) {
  signalfd_siginfo info{};
  return read(signal_fd, &info, sizeof info) == static_cast<ssize_t>(sizeof info);
}

/// What STATUS= says: one line an operator understands from `systemctl status`.
std::string status_line(const Telemetry& t, bool ready) {
  if (!t.faults.empty()) return "faulted: " + fault_names(t.faults) + "; holding still until clear";
  if (!ready) {
    return std::string("bringing up the hand: joints ") + to_string(t.joint_link) + ", tactile " +
           to_string(t.tactile_link);
  }
  if (t.axes == AxesState::powering) {
    const std::string then = t.after_axes != Command::none ? std::string("; then ") + to_string(t.after_axes) : "";
    return "powering the axes and turning the base to the opposed posture" + then;
  }
  if (t.axes == AxesState::off) {
    return "idle: axes off; the first close or open powers them and turns the base to the opposed posture";
  }
  return std::string("running: ") + to_string(t.state) + (t.grasp_established ? ", object held" : "");
}

/// What the RS-232 joint link's CRC16 caught since the last such line.
std::string crc_line(const LoopReport& report, std::uint64_t errors_before, std::uint64_t refusals_before) {
  char text[320];
  std::string line = "joint link: ";
  if (report.joint_crc_errors != errors_before) {
    std::snprintf(text, sizeof text,
                  "%llu binary replies with a bad CRC16 rejected (%llu in all; the last carried 0x%04X, its bytes "
                  "give 0x%04X)",
                  static_cast<unsigned long long>(report.joint_crc_errors - errors_before),
                  static_cast<unsigned long long>(report.joint_crc_errors), report.joint_last_bad_crc_carried,
                  report.joint_last_bad_crc_computed);
    line += text;
  }
  if (report.joint_crc_refusals != refusals_before) {
    std::snprintf(text, sizeof text, "%s%llu requests the hand received with a bad CRC16 (crc_error; %llu in all)",
                  report.joint_crc_errors != errors_before ? ", " : "",
                  static_cast<unsigned long long>(report.joint_crc_refusals - refusals_before),
                  static_cast<unsigned long long>(report.joint_crc_refusals));
    line += text;
  }
  return line + "; each request sent again after a resync: check the RS-232 cable and its ground";
}

/// The joint readings not believed since the last such line, with the latest as evidence.
std::string rejected_readings_line(const LoopReport& report, std::uint64_t rejected_before) {
  const RejectedReading& last = report.joint_last_rejected;
  char text[320];
  std::snprintf(
      text, sizeof text,
      "joint link: %llu readings not believed (%llu in all); the last had axis %d at %.4g deg, %s %.4g deg "
      "by more than %.3g deg: damaged replies, check the link",
      static_cast<unsigned long long>(report.joint_readings_rejected - rejected_before),
      static_cast<unsigned long long>(report.joint_readings_rejected), last.axis, last.value_deg,
      last.kind == RejectedReading::Kind::too_fast ? "off the reading before it," : "off the way of its move,",
      last.reference_deg, last.bound_deg);
  return text;
}

/// The tactile frames not believed since the last such line, with the latest as evidence.
std::string rejected_frames_line(const LoopReport& report, std::uint64_t rejected_before) {
  const RejectedFrame& last = report.tactile_last_rejected;
  char text[320];
  const auto count = static_cast<unsigned long long>(report.tactile_frames_rejected - rejected_before);
  const auto total = static_cast<unsigned long long>(report.tactile_frames_rejected);
  if (last.kind == RejectedFrame::Kind::backwards) {
    std::snprintf(text, sizeof text,
                  "tactile link: %llu frames not believed (%llu in all); the last was stamped %u ms, before the frame "
                  "believed before it (%u ms): check the tactile controller",
                  count, total, last.timestamp_ms, last.previous_timestamp_ms);
  } else {
    std::snprintf(text, sizeof text,
                  "tactile link: %llu frames not believed (%llu in all); the last (stamped %u ms) had texel %zu at %u, "
                  "above the 12 bits a pad measures: check the tactile controller",
                  count, total, last.timestamp_ms, last.texel, static_cast<unsigned>(last.value));
  }
  return text;
}

/// Opens both links, serving the command socket meanwhile; false when asked to stop first.
bool open_links(const DaemonConfig& config, CommandServer& server, ServiceNotifier& notifier, int signal_fd,
                std::optional<HandTransport>& joints, std::optional<HandTransport>& tactile) {
  std::string last_error;
  double next_try_s = 0.0;
  while (!joints || !tactile) {
    if (now_s() >= next_try_s) {
      std::string error;
      if (!joints) {
        auto opened = HandTransport::open(config.joints, "joint link");
        if (opened.transport) {
          // Checked once the interface is known to be there and up, before anything is sent on it.
          const BitrateVerdict bitrate = check_joint_interface(config.joints);
          if (bitrate.action == BitrateVerdict::Action::refuse) {
            error = "joint link: " + bitrate.message;
          } else {
            if (!bitrate.message.empty()) {
              const bool warn = bitrate.action == BitrateVerdict::Action::warn;
              journal_log(warn ? LogEvent::joint_bitrate_warning : LogEvent::joint_bitrate_note,
                          "joint link: " + bitrate.message);
            }
            joints.emplace(std::move(*opened.transport));
          }
        } else {
          error = opened.error;
        }
      }
      if (!tactile) {
        auto opened = HandTransport::open(config.tactile, "tactile link");
        if (opened.transport)
          tactile.emplace(std::move(*opened.transport));
        else
          error += (error.empty() ? "" : "; ") + opened.error;
      }
      if (!error.empty() && error != last_error) {
        journal_log(LogEvent::link_open_failed, error + " (trying again every 2 s)");
        notifier.status("waiting for the hand's links: " + error);
      }
      last_error = error;
      next_try_s = now_s() + kLinkRetry_s;
    }
    server.poll(kPollMs);
    if (stop_requested(signal_fd)) return false;
  }
  journal_log(LogEvent::links_opened,
              "joint link " + joints->description() + ", tactile link " + tactile->description());
  return true;
}

int run(const Arguments& args) {
  // Exit 2 for every configuration error, those found in the file and those found beside it (a
  // missing group), all listed at once, with --check-config and at start alike: the unit does not
  // restart the daemon on it (RestartPreventExitStatus=2), since only an edit fixes it.
  const ConfigResult loaded = load_config(args.config_path);
  std::vector<std::string> errors = loaded.config ? check_for_start(loaded) : loaded.errors;
  if (!errors.empty()) {
    // Under journald each is an entry of its own kind; on a terminal the lines stay as they were.
    for (const std::string& error : errors) {
      if (!args.check_only && journal_log_is_structured()) {
        journal_log(LogEvent::config_error, error, {{"CONFIG_FILE", args.config_path}});
      } else {
        std::fprintf(stderr, "sdh-teleopd: %s\n", error.c_str());
      }
    }
    return 2;
  }
  if (args.check_only) {
    std::printf("%s: ok\n", args.config_path.c_str());
    return 0;
  }
  const DaemonConfig& config = *loaded.config;
  const int signal_fd = signal_descriptor();
  ServiceNotifier notifier;
  journal_log(LogEvent::daemon_starting, "starting with " + args.config_path + "; " + notifier.describe());

  ListenSocket::Opened listening = ListenSocket::open(config.socket_path, config.socket_group);
  if (!listening.socket) {
    journal_log(LogEvent::startup_failed, listening.error);
    return 1;
  }
  journal_log(LogEvent::socket_listening, listening.socket->describe());

  ServerSettings limits = socket_settings(config);
  limits.operator_limits = {config.core.params, config.max_queued_steps};
  if (!config.socket_control_group.empty()) {
    const GroupLookup control = look_up_group(config.socket_control_group, "socket.control_group");
    if (!control.gid) {  // checked above; a group removed since
      journal_log(LogEvent::config_error, control.error, {{"CONFIG_FILE", args.config_path}});
      return 2;
    }
    // Root may always; anyone else by the groups it had when it connected.
    limits.may_control = [gid = *control.gid](const PeerCredentials& peer) {
      return peer.uid == 0 || in_group(peer, gid);
    };
    limits.control_group = config.socket_control_group;
  }

  // The queues and the tick are large and are made once here, never on the real-time thread.
  auto queues = std::make_unique<ControlQueues>();
  CommandServer server(listening.socket->fd(), *queues, std::move(limits),
                       [](LogEvent event, const std::string& line, std::span<const LogField> fields) {
                         journal_log(event, line, fields);
                       });

  std::optional<HandTransport> joints;
  std::optional<HandTransport> tactile;
  if (!open_links(config, server, notifier, signal_fd, joints, tactile)) return 0;

  auto tick = std::make_unique<ControlTick>(config, *queues);
  ControlThread control(config, *tick, *joints, *tactile);
  const rt::RealtimeReport realtime = control.start();
  if (!realtime.problems.empty()) {
    journal_log(realtime.ok ? LogEvent::realtime_degraded : LogEvent::startup_failed,
                "real-time set-up: " + realtime.problems);
  }
  if (!realtime.ok) return 1;
  server.set_control_running(true);

  std::optional<WatchdogGate> watchdog;
  if (notifier.watchdog().enabled) watchdog.emplace(notifier.watchdog().ping_interval_s, control.heartbeat());
  double next_watchdog_check_s = 0.0;
  bool ready = false;
  std::string status;
  TelemetryLog telemetry_log(joints->description(), tactile->description(), kSilentLinkReport_s);
  server.set_telemetry_observer([&telemetry_log](const Telemetry& t) { telemetry_log.update(t); });
  // The flight recorder's files: written here, on this thread, whenever the control thread has
  // frozen its ring (a fault latched, the object lost, `dump`).
  DumpWriter dumps(config.recorder_directory, static_cast<std::size_t>(config.recorder_max_files), config.core,
                   config.loop_rate_hz);
  bool resumed_logged = false;
  std::uint64_t crc_errors_logged = 0, crc_refusals_logged = 0, rejected_readings_logged = 0;
  std::uint64_t rejected_frames_logged = 0;
  double next_crc_report_s = 0.0, next_rejection_report_s = 0.0, next_frame_rejection_report_s = 0.0;
  while (!stop_requested(signal_fd)) {
    server.poll(socket_poll_ms(server.has_clients(), config.loop_rate_hz));
    if (const std::optional<DumpResult> dump = dumps.poll(tick->recorder(), unix_s())) {
      journal_log(dump->ok ? LogEvent::dump_written : LogEvent::dump_failed, DumpWriter::journal_line(*dump));
      if (dump->request_id) server.answer(*dump->request_id, DumpWriter::reply(*dump));
    }
    if (server.has_telemetry()) {
      const Telemetry& t = server.latest_telemetry();
      if (!ready && t.joint_link == LinkPhase::up && t.tactile_link == LinkPhase::up) {
        ready = true;
        const std::string line = status_line(t, ready);
        notifier.ready(line);
        status = line;
        journal_log(LogEvent::hand_up, "hand up: " + line);
      }
      const std::string line = status_line(t, ready);
      if (line != status) {
        notifier.status(line);
        status = line;
      }
    }
    if (server.latest_report().resumed_grasp && !resumed_logged) {
      resumed_logged = true;
      journal_log(LogEvent::grasp_resumed, "resumed the grasp the hand held from before the restart");
    }
    if (const LoopReport& report = server.latest_report();
        (report.joint_crc_errors != crc_errors_logged || report.joint_crc_refusals != crc_refusals_logged) &&
        now_s() >= next_crc_report_s) {
      journal_log(LogEvent::joint_crc_errors, crc_line(report, crc_errors_logged, crc_refusals_logged));
      crc_errors_logged = report.joint_crc_errors;
      crc_refusals_logged = report.joint_crc_refusals;
      next_crc_report_s = now_s() + kCrcReport_s;
    }
    if (const LoopReport& report = server.latest_report();
        report.joint_readings_rejected != rejected_readings_logged && now_s() >= next_rejection_report_s) {
      journal_log(LogEvent::joint_readings_rejected, rejected_readings_line(report, rejected_readings_logged));
      rejected_readings_logged = report.joint_readings_rejected;
      next_rejection_report_s = now_s() + kCrcReport_s;
    }
    if (const LoopReport& report = server.latest_report();
        report.tactile_frames_rejected != rejected_frames_logged && now_s() >= next_frame_rejection_report_s) {
      journal_log(LogEvent::tactile_frames_rejected, rejected_frames_line(report, rejected_frames_logged));
      rejected_frames_logged = report.tactile_frames_rejected;
      next_frame_rejection_report_s = now_s() + kCrcReport_s;
    }
    if (watchdog && now_s() >= next_watchdog_check_s) {
      next_watchdog_check_s = now_s() + watchdog->check_interval_s();
      if (watchdog->should_ping(control.heartbeat(), now_s())) notifier.watchdog_ping();
    }
  }
  notifier.stopping("stopping: the hand keeps its last targets and holds what it grasps");
  journal_log(LogEvent::daemon_stopping, "stopping on a signal; the hand keeps its last targets");
  control.stop();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int status = 0;
  const std::optional<Arguments> args = parse_arguments(argc, argv, status);
  if (!args) return status;
  return run(*args);
}
