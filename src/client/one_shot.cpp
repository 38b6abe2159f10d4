// SPDX-License-Identifier: Apache-2.0
#include "one_shot.hpp"

#include "exit_status.hpp"
#include "receive_lines.hpp"
#include "reply_matcher.hpp"
#include "stop_signals.hpp"
#include "telemetry_csv.hpp"
#include "telemetry_record.hpp"
#include "unix_connection.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <optional>
#include <string>

namespace sdh::client {

namespace {

/// Bad telemetry lines reported one by one before only the count is: a daemon gone wrong at
/// the control rate must not bury the terminal.
constexpr int kReportedBadLines = 5;
/// Enough of a bad line to recognise it.
constexpr std::size_t kQuotedBytes = 80;

std::string quoted(std::string_view line) {
  return "'" + std::string(line.substr(0, kQuotedBytes)) + (line.size() > kQuotedBytes ? "…'" : "'");
}

std::string command_text(const Request& request) {
  std::string line = to_line(request);
  line.pop_back();
  return line;
}

class OneShot {
 public:
  OneShot(const ClientOptions& options, std::ostream& out, std::ostream& err)
      : options_(options), out_(out), err_(err) {}

  int run() {
    auto opened = UnixConnection::connect(options_.socket_path);
    if (!opened.connection) {
      err_ << "sdh-teleop: " << opened.error << '\n';
      return kExitCannotConnect;
    }
    UnixConnection& connection = *opened.connection;
    // watch and record run until stopped; a plain command keeps the default: killed at once.
    std::optional<StopSignals> stop;
    if (options_.mode != Mode::command) stop.emplace();

    std::string send_error;
    if (!connection.send_all(to_line(options_.request), options_.timeout_s, send_error)) {
      err_ << "sdh-teleop: " << send_error << '\n';
      return kExitConnectionLost;
    }
    matcher_.sent(options_.request);
    const auto reply_deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(options_.timeout_s);

    LineSplitter splitter;
    while (!status_) {
      double wait_s = -1.0;
      if (awaiting_reply()) {
        wait_s = std::chrono::duration<double>(reply_deadline - std::chrono::steady_clock::now()).count();
        if (wait_s <= 0.0) {
          err_ << "sdh-teleop: no reply from the daemon to '" << command_text(options_.request) << "' within "
               << options_.timeout_s << " s\n";
          return kExitBadReply;
        }
      }
      pollfd p{connection.fd(), POLLIN, 0};
      // A plain command waits in slices of at most a second; the deadline is checked above.
      const int ready =
          stop ? stop->wait(&p, 1, wait_s) : ::poll(&p, 1, static_cast<int>(std::min(wait_s, 1.0) * 1000.0) + 1);
      if (stop && stop->requested()) return finish(options_.mode == Mode::calibrate ? interrupted() : kExitOk);
      if (ready < 0 && errno != EINTR) {
        err_ << "sdh-teleop: waiting for the daemon failed: " << std::strerror(errno) << '\n';
        return finish(kExitConnectionLost);
      }
      if (ready <= 0) continue;

      const Received r = receive_lines(connection, splitter, [this](std::string_view line) { on_line(line); });
      if (r.overlong_lines > 0) {
        err_ << "sdh-teleop: skipped " << r.overlong_lines << " line(s) longer than " << kMaxReceivedLineBytes
             << " bytes\n";
      }
      if (status_) break;
      if (r.status == UnixConnection::ReadStatus::closed || r.status == UnixConnection::ReadStatus::failed) {
        err_ << "sdh-teleop: " << (r.status == UnixConnection::ReadStatus::failed ? r.error + ": " : "")
             << (awaiting_reply()
                     ? "the daemon closed the connection before replying to '" + command_text(options_.request) + "'"
                     : std::string("the daemon closed the connection"))
             << '\n';
        return finish(kExitConnectionLost);
      }
    }
    return finish(*status_);
  }

 private:
  bool awaiting_reply() const { return matcher_.waiting() > 0; }

  void on_line(std::string_view line) {
    if (status_) return;  // the rest of a read that ended the run
    const Match m = matcher_.on_line(line);
    switch (m.outcome) {
      case MatchOutcome::answered: return on_reply(m);
      case MatchOutcome::mismatched:
        err_ << "sdh-teleop: the daemon's reply " << quoted(line) << " does not answer '" << command_text(*m.request)
             << "'\n";
        status_ = kExitBadReply;
        return;
      case MatchOutcome::unsolicited:
        err_ << "sdh-teleop: ignored a reply to no command: " << quoted(line) << '\n';
        return;
      case MatchOutcome::telemetry: return on_telemetry(line);
    }
  }

  void on_reply(const Match& m) {
    if (m.line.kind == LineKind::err) {
      err_ << "sdh-teleop: " << command_text(*m.request) << ": err " << m.line.error_code << ' '
           << error_code_name(m.line.error_code) << (m.line.text.empty() ? "" : ": ") << m.line.text << '\n';
      status_ = kExitDaemonError;
      return;
    }
    if (options_.mode == Mode::command) {
      out_ << m.line.text << '\n' << std::flush;
      status_ = kExitOk;
      return;
    }
    if (options_.mode == Mode::record) open_recording();
  }

  void on_telemetry(std::string_view line) {
    // The daemon sends telemetry only after `ok watch`; lines before it belong to nothing here.
    if (awaiting_reply() || options_.mode == Mode::command) return;
    if (options_.mode == Mode::watch) {
      out_ << line << '\n' << std::flush;
      return;
    }
    TelemetryParse parsed = parse_telemetry_line(line);
    if (!parsed.record) {
      if (++bad_lines_ <= kReportedBadLines) {
        err_ << "sdh-teleop: telemetry line skipped (" << parsed.error << "): " << quoted(line) << '\n';
      }
      return;
    }
    if (options_.mode == Mode::calibrate) return on_calibration_reading(*parsed.record);
    if (!window_.keeps(*parsed.record)) {
      status_ = kExitOk;
      return;
    }
    // Flushed row by row, so a recording cut short by a kill or a crash is usable up to there.
    csv_ << csv_row(*parsed.record, std::chrono::system_clock::now()) << std::flush;
    if (!csv_) return write_failed();
    ++rows_;
  }

  void on_calibration_reading(const TelemetryRecord& record) {
    if (calibration_.add(record)) return;
    const PadCalibrationResult result = calibration_.result();
    if (!result.ok()) {
      err_ << "sdh-teleop: calibrate: " << result.error << '\n';
      status_ = kExitNoCalibration;
      return;
    }
    out_ << describe(options_.calibration, result) << std::flush;
    status_ = kExitOk;
  }

  void open_recording() {
    csv_.open(options_.record_path, std::ios::out | std::ios::trunc);
    if (csv_) csv_ << csv_header() << std::flush;
    if (!csv_) return write_failed();
    recording_ = true;
  }

  void write_failed() {
    err_ << "sdh-teleop: cannot write " << options_.record_path << ": " << std::strerror(errno) << '\n';
    status_ = kExitCannotWrite;
  }

  /// A calibration stopped before its readings were complete gives no scale.
  int interrupted() {
    err_ << "sdh-teleop: calibrate: interrupted after " << calibration_.result().readings << " reading(s); no scale\n";
    return kExitNoCalibration;
  }

  int finish(int status) {
    if (recording_) {
      err_ << "sdh-teleop: recorded " << rows_ << " row(s) in " << options_.record_path;
      if (bad_lines_ > 0) err_ << "; skipped " << bad_lines_ << " bad telemetry line(s)";
      err_ << '\n';
    }
    return status;
  }

  const ClientOptions& options_;
  std::ostream& out_;
  std::ostream& err_;
  ReplyMatcher matcher_;
  std::optional<int> status_;  ///< set when the run is over
  RecordWindow window_{options_.record_seconds};
  PadCalibration calibration_{options_.calibration};
  std::ofstream csv_;
  bool recording_ = false;
  long rows_ = 0;
  int bad_lines_ = 0;
};

}  // namespace

int run_one_shot(const ClientOptions& options, std::ostream& out, std::ostream& err) {
  return OneShot(options, out, err).run();
}

}  // namespace sdh::client
