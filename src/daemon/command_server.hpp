// SPDX-License-Identifier: Apache-2.0
#pragma once
// The command socket's server, on a non-real-time thread: accepts clients on a listening Unix
// stream socket, reads their lines, answers what it can itself (status, watch, help, bad lines),
// hands motion commands and clear to the control thread through the request queue, and writes
// the control thread's replies back in each client's order. Telemetry from the control thread is
// kept for status and fanned out to watching clients.
//
// Nobody waits for anybody, and nobody is locked out (README "The command socket"):
// - Sockets are non-blocking. A client with max_pending_replies replies not yet written to its
//   socket is not read further until they have gone (back-pressure): every command read is
//   answered, however many a client writes before it reads. Watch lines that do not fit a
//   client's output buffer are dropped for that client and counted.
// - A client that neither sends a line nor takes what it is sent for idle_timeout_s is
//   disconnected; a watcher that keeps up with its lines is never idle.
// - Beyond max_clients, control_slots more connections are taken for stop, open, status and help
//   only, so that an operator can stop the hand however many clients hold the ordinary slots.
// - At most max_accepts_per_s connections are accepted a second; the others wait in the kernel's
//   backlog, in order, and are not refused.
// - Peers that may_control refuses are read-only: status, watch and help.
// - The per-connection journal lines are bounded: beyond log_lines_per_window in a window of
//   log_window_s, one summary line says how many there were.

#include "control_messages.hpp"
#include "journal_log.hpp"
#include "line_assembler.hpp"
#include "peer_credentials.hpp"
#include "reply_text.hpp"

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <utility>

namespace sdh::daemon {

struct ServerSettings {
  /// Replies and watch lines waiting for one client, at most.
  std::size_t max_output_bytes = 64 * 1024;
  /// Ordinary client slots (socket.max_clients).
  std::size_t max_clients = 32;
  /// Connections taken beyond max_clients, for stop, open, status and help only. When these are
  /// taken too, the oldest of them without a reply due makes room for the newest.
  std::size_t control_slots = 2;
  /// Replies one client may have waiting (its commands answered or not yet, not yet written to
  /// its socket); at this many its further commands are not read until some have gone.
  std::size_t max_pending_replies = 32;
  /// Requests in flight to the control thread, all clients together, at most (no more than the
  /// reply queue holds, so that the control thread never drops a reply); the last
  /// stop_open_reserve of them only stop and open may take, so that no flood of turns keeps them out.
  std::size_t max_requests_in_flight = ReplyQueue::capacity();
  std::size_t stop_open_reserve = 8;
  /// A client that neither sends a line nor takes what it is sent for this long is disconnected
  /// (socket.idle_timeout_s); one in a control slot after control_idle_timeout_s.
  double idle_timeout_s = 120.0;
  double control_idle_timeout_s = 10.0;
  /// Connections accepted a second, with a burst of as many (socket.max_accepts_per_s).
  double max_accepts_per_s = 50.0;
  /// Per-connection journal lines (connected, left, dropped) logged one by one in a window; the
  /// rest are counted and summed up in one line when the window ends.
  double log_window_s = 10.0;
  std::size_t log_lines_per_window = 10;
  /// Whether a peer may send the commands that change anything (close, open, cw, ccw, stop,
  /// clear); empty: every peer may. `control_group` names the group in refusals.
  std::function<bool(const PeerCredentials&)> may_control;
  std::string control_group;
  /// The configuration's limits, as `status --json` reports them.
  OperatorLimits operator_limits{};
  /// Seconds on a monotonic clock; empty: CLOCK_MONOTONIC. Tests pass their own.
  std::function<double()> clock;
};

/// How long the socket thread may sleep in CommandServer::poll. A client's replies and watch
/// lines come from the control thread's queues, which nothing signals, so with a client they are
/// looked at every 5 ms. With none only the telemetry queue must not fill (it is looked at when a
/// quarter of it has come) and the journal's fault lines and the watchdog wait at most 100 ms; a
/// client connecting wakes the thread at once.
int socket_poll_ms(bool clients_connected, double loop_rate_hz);

class CommandServer {
 public:
  /// `listen_fd`: a listening, non-blocking AF_UNIX stream socket; the server does not own it.
  /// `log` receives one line per client connected or dropped, with the peer's credentials in it
  /// and as the fields PEER_PID, PEER_UID and PEER_USER (when the peer has them), within the
  /// bound of ServerSettings::log_lines_per_window, and the summary lines beyond it; each with its
  /// kind: client_connected, client_left, client_dropped, client_lines_summarised.
  using Log = std::function<void(LogEvent event, const std::string& line, std::span<const LogField> fields)>;
  CommandServer(int listen_fd, ControlQueues& queues, ServerSettings settings, Log log);
  ~CommandServer();
  CommandServer(const CommandServer&) = delete;
  CommandServer& operator=(const CommandServer&) = delete;

  /// Waits up to `timeout_ms` for socket activity, then serves it, drains the control thread's
  /// queues and writes what is due. Call in a loop, socket_poll_ms() apart at most.
  void poll(int timeout_ms);
  bool has_clients() const { return counters_.clients > 0; }

  /// Whether a control thread consumes the request queue; until then motion commands are
  /// answered not_ready here.
  void set_control_running(bool running) { control_running_ = running; }

  /// Answers a request the control thread took without a reply of its own (a `dump`, which the
  /// flight recorder's writer answers once the file is written); nothing when its client left.
  void answer(std::uint64_t request_id, std::string text);

  /// Called with every telemetry record drained, in order (the journal's log of events).
  void set_telemetry_observer(std::function<void(const Telemetry&)> observer) { observer_ = std::move(observer); }

  const Telemetry& latest_telemetry() const { return telemetry_; }
  bool has_telemetry() const { return has_telemetry_; }
  const LoopReport& latest_report() const { return report_; }
  const ServerCounters& counters() const { return counters_; }

 private:
  struct Client;

  double now() const;
  void refill_accepts();
  void accept_clients();
  /// Takes the connection into an ordinary slot or a control slot; false when there is none.
  bool find_slot(bool& control_slot);
  std::size_t ordinary_clients() const;
  void read_client(Client& client);
  /// Serves the lines read and not yet served, until the client must wait for its replies.
  void serve_input(Client& client);
  bool must_wait(const Client& client) const;
  /// Serves one line; false when it must wait for room in the queue to the control thread.
  bool handle_line(Client& client, std::string_view line, bool too_long);
  void queue_text(Client& client, std::string text);
  void drain_control_queues();
  void flush(Client& client);
  void update_interest(Client& client);
  void drop_idle(Client& client, double now_s);
  /// left: the peer hung up or closed after all was answered; peer: a socket error.
  enum class DropCause : std::uint8_t { left, peer, idle, evicted };
  void drop(Client& client, const std::string& reason, DropCause cause = DropCause::peer);
  void log_client(const Client& client, LogEvent event, const std::string& what);
  void log_summary(bool window_over);
  void remove_closed();

  int listen_fd_;
  int epoll_fd_ = -1;
  ControlQueues& queues_;
  ServerSettings settings_;
  Log log_;
  std::function<void(const Telemetry&)> observer_;
  bool control_running_ = false;

  std::unordered_map<std::uint64_t, std::unique_ptr<Client>> clients_;  ///< by client number
  std::unordered_map<std::uint64_t, std::uint64_t> request_client_;     ///< request id → client number
  std::uint64_t next_client_ = 1;
  std::uint64_t next_request_ = 1;

  /// Accepts due, a token bucket refilled at max_accepts_per_s up to as many.
  double accept_tokens_ = 0.0;
  double accept_refilled_s_ = 0.0;
  bool listening_ = true;  ///< the listening socket is polled (false while no accept is due)

  /// The journal window: its start, lines logged in it, and what was not logged one by one.
  struct LogWindow {
    std::optional<double> start_s;
    std::size_t lines = 0;
    std::uint64_t connected = 0, left = 0, suppressed = 0;
    std::map<std::string, std::uint64_t> suppressed_by_peer;  ///< at most a few peers named
  } log_window_;

  Telemetry telemetry_{};
  bool has_telemetry_ = false;
  LoopReport report_{};
  ServerCounters counters_{};
};

}  // namespace sdh::daemon
