// SPDX-License-Identifier: Apache-2.0
#include "interactive.hpp"

#include "exit_status.hpp"
#include "receive_lines.hpp"
#include "reconnect_backoff.hpp"
#include "stop_signals.hpp"
#include "ui_model.hpp"
#include "ui_screen.hpp"
#include "unix_connection.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <optional>
#include <stdexcept>

namespace sdh::client {

namespace {

using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

/// At most 20 redraws a second: the eye gains nothing from more, and the daemon's telemetry
/// comes at the control rate.
constexpr auto kRedrawInterval = std::chrono::milliseconds(50);
/// A command must not freeze the view when the daemon stops reading.
constexpr double kSendTimeout_s = 1.0;

Clock::duration after(double seconds) { return std::chrono::duration_cast<Clock::duration>(Seconds(seconds)); }

class Interactive {
 public:
  explicit Interactive(const ClientOptions& options) : options_(options), model_(options.socket_path) {}

  int run() {
    StopSignals stop;  // made before the screen and so undone after it
    Screen screen;
    Clock::time_point last_draw = Clock::now() - kRedrawInterval;
    bool force_draw = true;
    while (!stop.requested()) {
      const Clock::time_point now = Clock::now();
      model_.set_time(Seconds(now - started_).count());
      if (!connection_ && now >= next_attempt_) try_connect(now);
      if ((model_.changed() && now - last_draw >= kRedrawInterval) || force_draw) {
        screen.draw(model_.rows());
        model_.mark_drawn();
        last_draw = now;
        force_draw = false;
      }

      Seconds wait{1.0};
      if (model_.changed()) wait = std::min(wait, Seconds(last_draw + kRedrawInterval - now));
      if (!connection_) wait = std::min(wait, Seconds(next_attempt_ - now));
      pollfd fds[2] = {{STDIN_FILENO, POLLIN, 0}, {connection_ ? connection_->fd() : -1, POLLIN, 0}};
      if (stop.wait(fds, 2, std::max(wait.count(), 0.0)) < 0) throw std::runtime_error("poll failed");

      // The terminal went away (a closed window): nobody is left to show anything to.
      if ((fds[0].revents & (POLLHUP | POLLERR)) != 0) return kExitOk;
      model_.set_time(Seconds(Clock::now() - started_).count());
      while (const std::optional<Key> key = screen.read_key()) {
        if (key->kind == Key::Kind::quit) return kExitOk;
        if (key->kind == Key::Kind::resize) force_draw = true;
        if (key->kind == Key::Kind::action) on_action(key->action);
      }
      if (connection_ && (fds[1].revents & (POLLIN | POLLHUP | POLLERR)) != 0) receive();
    }
    return kExitOk;
  }

 private:
  void try_connect(Clock::time_point now) {
    auto opened = UnixConnection::connect(options_.socket_path);
    if (!opened.connection) {
      model_.on_unreachable(opened.error);
      next_attempt_ = now + after(backoff_.after_failure_s());
      return;
    }
    connection_ = std::move(opened.connection);
    splitter_.reset();
    backoff_.reset();
    for (const Request& request : model_.on_connected()) {
      if (!send(request)) return;
    }
  }

  void on_action(Action action) {
    if (const std::optional<Request> request = model_.on_action(action)) send(*request);
  }

  /// False when the connection failed and was dropped.
  bool send(const Request& request) {
    std::string error;
    if (connection_->send_all(to_line(request), kSendTimeout_s, error)) return true;
    model_.on_send_failed(request, error);
    drop(error);
    return false;
  }

  void receive() {
    const Received r = receive_lines(*connection_, splitter_, [this](std::string_view line) { model_.on_line(line); });
    if (r.status == UnixConnection::ReadStatus::closed) drop("the daemon closed the connection");
    if (r.status == UnixConnection::ReadStatus::failed) drop(r.error);
  }

  void drop(const std::string& reason) {
    connection_.reset();
    model_.on_disconnected(reason);
    next_attempt_ = Clock::now() + after(backoff_.after_failure_s());
  }

  const ClientOptions& options_;
  UiModel model_;
  ReconnectBackoff backoff_;
  std::optional<UnixConnection> connection_;
  LineSplitter splitter_;
  const Clock::time_point started_ = Clock::now();
  Clock::time_point next_attempt_ = Clock::now();
};

}  // namespace

int run_interactive(const ClientOptions& options, std::ostream& err) {
  if (!::isatty(STDIN_FILENO) || !::isatty(STDOUT_FILENO)) {
    err << "sdh-teleop: the interactive view needs a terminal; scripts give a command (sdh-teleop --help)\n";
    return kExitUsage;
  }
  try {
    return Interactive(options).run();
  } catch (const std::exception& e) {
    err << "sdh-teleop: " << e.what() << '\n';
    return kExitUsage;
  }
}

}  // namespace sdh::client
