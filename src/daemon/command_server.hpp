#pragma once
// The command socket's server, on a non-real-time thread: accepts clients on a listening Unix
// stream socket, reads their lines, answers what it can itself (status, watch, help, bad lines),
// hands motion commands and clear to the control thread through the request queue, and writes
// the control thread's replies back in each client's order. Telemetry from the control thread is
// kept for status and fanned out to watching clients.
//
// Nobody waits for anybody: sockets are non-blocking; a client whose replies no longer fit its
// output buffer is disconnected (it stopped reading), and watch lines that do not fit are
// dropped for that client and counted.

#include "control_messages.hpp"
#include "journal_log.hpp"
#include "line_assembler.hpp"
#include "reply_text.hpp"

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <unordered_map>
#include <utility>

namespace sdh::daemon {

struct ServerSettings {
  /// Replies and watch lines waiting for one client, at most.
  std::size_t max_output_bytes = 64 * 1024;
  /// Clients beyond this are told so and disconnected.
  std::size_t max_clients = 32;
  /// Replies one client may have waiting (its commands answered or not yet, not yet sent);
  /// a client past it sends without reading and is disconnected.
  std::size_t max_waiting_replies = 256;
};

class CommandServer {
 public:
  /// `listen_fd`: a listening, non-blocking AF_UNIX stream socket; the server does not own it.
  /// `log` receives one line per client connected or dropped, with the peer's credentials in it
  /// and as the fields PEER_PID, PEER_UID and PEER_USER (when the peer has them).
  using Log = std::function<void(const std::string& line, std::span<const LogField> fields)>;
  CommandServer(int listen_fd, ControlQueues& queues, const ServerSettings& settings, Log log);
  ~CommandServer();
  CommandServer(const CommandServer&) = delete;
  CommandServer& operator=(const CommandServer&) = delete;

  /// Waits up to `timeout_ms` for socket activity, then serves it, drains the control thread's
  /// queues and writes what is due. Call in a loop, a few milliseconds apart at most.
  void poll(int timeout_ms);

  /// Whether a control thread consumes the request queue; until then motion commands are
  /// answered not_ready here.
  void set_control_running(bool running) { control_running_ = running; }

  /// Called with every telemetry record drained, in order (the journal's log of events).
  void set_telemetry_observer(std::function<void(const Telemetry&)> observer) { observer_ = std::move(observer); }

  const Telemetry& latest_telemetry() const { return telemetry_; }
  bool has_telemetry() const { return has_telemetry_; }
  const LoopReport& latest_report() const { return report_; }
  const ServerCounters& counters() const { return counters_; }

 private:
  struct Client;

  void accept_clients();
  void read_client(Client& client);
  void handle_line(Client& client, std::string_view line, bool too_long);
  void queue_text(Client& client, std::string text);
  /// Drops `client` when it has too many replies waiting; returns whether it did.
  bool too_many_slots(Client& client);
  void drain_control_queues();
  void flush(Client& client);
  enum class DropCause : std::uint8_t { peer, slow_reader };
  void drop(Client& client, const char* reason, DropCause cause = DropCause::peer);
  void log_client(const Client& client, const char* what) const;
  void remove_closed();

  int listen_fd_;
  int epoll_fd_ = -1;
  ControlQueues& queues_;
  ServerSettings settings_;
  Log log_;
  std::function<void(const Telemetry&)> observer_;
  bool control_running_ = false;

  std::unordered_map<std::uint64_t, std::unique_ptr<Client>> clients_;  ///< by client number
  std::unordered_map<std::uint64_t, std::uint64_t> request_client_;      ///< request id → client number
  std::uint64_t next_client_ = 1;
  std::uint64_t next_request_ = 1;

  Telemetry telemetry_{};
  bool has_telemetry_ = false;
  LoopReport report_{};
  ServerCounters counters_{};
};

}  // namespace sdh::daemon
