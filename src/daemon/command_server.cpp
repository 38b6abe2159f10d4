// SPDX-License-Identifier: Apache-2.0
#include "command_server.hpp"

#include "sdh/rt/periodic_loop.hpp"

#include <sys/epoll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <optional>

namespace sdh::daemon {

namespace {

/// Bytes read from one client per wake-up: a flooding client cannot starve the others.
constexpr std::size_t kReadChunk = 4096;
/// Peers named in a journal summary line, at most.
constexpr std::size_t kSummaryPeers = 4;

/// Whether a verb changes anything: refused to read-only peers.
bool changes_state(Verb verb) {
  switch (verb) {
    case Verb::status:
    case Verb::watch:
    case Verb::help: return false;
    default: return true;
  }
}

/// What a connection in a control slot may send.
bool allowed_in_control_slot(Verb verb) {
  return verb == Verb::stop || verb == Verb::open || verb == Verb::status || verb == Verb::help;
}

std::string seconds(double s) {
  std::array<char, 32> text{};
  std::snprintf(text.data(), text.size(), "%g", s);
  return text.data();
}

}  // namespace

struct CommandServer::Client {
  int fd = -1;
  std::uint64_t number = 0;
  std::string peer;  ///< its credentials described, or why there are none
  std::optional<PeerCredentials> credentials;
  bool may_control = true;
  bool control_slot = false;  ///< taken beyond max_clients: stop, open, status and help only
  LineAssembler lines;
  std::string in;  ///< bytes read and not yet served, in[in_pos…)
  std::size_t in_pos = 0;
  /// A line served but not taken: the queue to the control thread had no room for it.
  std::optional<std::string> held;
  /// Replies in the order their commands arrived; one waits for the control thread until ready.
  struct Slot {
    std::uint64_t request = 0;
    bool ready = false;
    std::string text;
  };
  std::deque<Slot> slots;
  std::string out;  ///< bytes to send; out[sent…) not yet sent
  std::size_t sent = 0;
  bool watching = false;
  bool input_closed = false;  ///< the client sent everything it will send
  bool reading = true;        ///< EPOLLIN is asked for
  bool closed = false;
  double active_s = 0.0;  ///< a line read from it, or bytes taken by it

  std::size_t unsent() const { return out.size() - sent; }
  bool has_input() const { return held || in_pos < in.size(); }
  bool awaits_control() const {
    return std::any_of(slots.begin(), slots.end(), [](const Slot& s) { return !s.ready; });
  }
};

CommandServer::CommandServer(int listen_fd, ControlQueues& queues, ServerSettings settings, Log log)
    : listen_fd_(listen_fd), queues_(queues), settings_(std::move(settings)), log_(std::move(log)) {
  epoll_fd_ = epoll_create1(EPOLL_CLOEXEC);
  epoll_event event{};
  event.events = EPOLLIN;
  event.data.u64 = 0;  // 0 is the listening socket; clients are numbered from 1
  epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, listen_fd_, &event);
  // As the configuration bounds them (socket.max_requests_in_flight, socket.stop_open_reserve):
  // never more in flight than the reply queue holds, and room for a turn beside the reserve.
  settings_.max_requests_in_flight =
      std::clamp<std::size_t>(settings_.max_requests_in_flight, 2, ReplyQueue::capacity());
  settings_.stop_open_reserve =
      std::clamp<std::size_t>(settings_.stop_open_reserve, 1, settings_.max_requests_in_flight - 1);
  accept_tokens_ = std::max(1.0, settings_.max_accepts_per_s);
  accept_refilled_s_ = now();
}

CommandServer::~CommandServer() {
  for (auto& [number, client] : clients_) close(client->fd);
  if (epoll_fd_ >= 0) close(epoll_fd_);
}

double CommandServer::now() const {
  return settings_.clock ? settings_.clock() : static_cast<double>(rt::monotonic_ns()) * 1e-9;
}

int socket_poll_ms(bool clients_connected, double loop_rate_hz) {
  constexpr int kClientPollMs = 5;
  constexpr int kIdlePollMs = 100;
  if (clients_connected) return kClientPollMs;
  const double quarter_queue_ms = 1000.0 * static_cast<double>(TelemetryQueue::capacity()) / 4.0 / loop_rate_hz;
  return std::clamp(static_cast<int>(quarter_queue_ms), kClientPollMs, kIdlePollMs);
}

void CommandServer::poll(int timeout_ms) {
  refill_accepts();
  if (!listening_) {
    // Wake up when the next accept is due rather than sleep past it.
    const double wait_s = (1.0 - accept_tokens_) / std::max(settings_.max_accepts_per_s, 1e-3);
    timeout_ms = std::min(timeout_ms, std::max(1, static_cast<int>(std::ceil(wait_s * 1000.0))));
  }
  std::array<epoll_event, 32> events{};
  const int n = epoll_wait(epoll_fd_, events.data(), static_cast<int>(events.size()), timeout_ms);
  ++counters_.wakeups;
  for (int i = 0; i < n; ++i) {
    const std::uint64_t number = events[i].data.u64;
    if (number == 0) {
      accept_clients();
      continue;
    }
    const auto it = clients_.find(number);
    if (it == clients_.end() || it->second->closed) continue;
    if (events[i].events & EPOLLIN) read_client(*it->second);
    if (!it->second->closed && (events[i].events & (EPOLLHUP | EPOLLERR)))
      drop(*it->second, "disconnected", DropCause::left);
  }
  refill_accepts();
  if (!listening_ && accept_tokens_ >= 1.0) accept_clients();
  drain_control_queues();
  const double now_s = now();
  for (auto& [number, client] : clients_) {
    if (client->closed) continue;
    flush(*client);
    serve_input(*client);
    if (client->closed) continue;
    if (client->input_closed && !client->has_input() && !client->watching && client->slots.empty() &&
        client->unsent() == 0) {
      drop(*client, "disconnected", DropCause::left);
      continue;
    }
    drop_idle(*client, now_s);
    if (!client->closed) update_interest(*client);
  }
  remove_closed();
  log_summary(false);
}

void CommandServer::refill_accepts() {
  const double t = now();
  const double rate = std::max(settings_.max_accepts_per_s, 1e-3);
  accept_tokens_ = std::min(std::max(1.0, rate), accept_tokens_ + (t - accept_refilled_s_) * rate);
  accept_refilled_s_ = t;
}

std::size_t CommandServer::ordinary_clients() const {
  return static_cast<std::size_t>(std::count_if(clients_.begin(), clients_.end(), [](const auto& entry) {
    return !entry.second->closed && !entry.second->control_slot;
  }));
}

bool CommandServer::find_slot(bool& control_slot) {
  control_slot = false;
  if (ordinary_clients() < settings_.max_clients) return true;
  control_slot = true;
  Client* oldest = nullptr;
  std::size_t in_control_slots = 0;
  for (auto& [number, client] : clients_) {
    if (client->closed || !client->control_slot) continue;
    ++in_control_slots;
    // One with a reply due keeps its slot: no command executed goes unanswered.
    if (client->slots.empty() && client->unsent() == 0 && (!oldest || client->number < oldest->number)) {
      oldest = client.get();
    }
  }
  if (in_control_slots < settings_.control_slots) return true;
  if (!oldest) return false;
  ++counters_.control_slot_evictions;
  drop(*oldest, "left its control slot to a newer connection (every client slot taken)", DropCause::evicted);
  return true;
}

void CommandServer::accept_clients() {
  while (accept_tokens_ >= 1.0) {
    const int fd = accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) break;  // EAGAIN: all taken; anything else is the peer's problem, not ours
    accept_tokens_ -= 1.0;
    ++counters_.connections;
    bool control_slot = false;
    if (!find_slot(control_slot)) {
      const std::string refusal = "err 9 too many clients (" + std::to_string(settings_.max_clients) + " and " +
                                  std::to_string(settings_.control_slots) + " control slots, each with a reply due)\n";
      (void)send(fd, refusal.data(), refusal.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
      close(fd);
      ++counters_.refused_connections;
      continue;
    }
    auto client = std::make_unique<Client>();
    client->fd = fd;
    client->number = next_client_++;
    client->control_slot = control_slot;
    if (control_slot) ++counters_.control_slot_connections;
    client->active_s = now();
    PeerCredentialsResult peer = read_peer_credentials(fd);
    client->peer = peer.credentials ? describe(*peer.credentials) : peer.error;
    client->credentials = std::move(peer.credentials);
    client->may_control =
        !settings_.may_control || (client->credentials && settings_.may_control(*client->credentials));
    epoll_event event{};
    event.events = EPOLLIN;
    event.data.u64 = client->number;
    epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, fd, &event);
    std::string what = "connected";
    if (control_slot) what += " in a control slot (stop, open, status and help only: every client slot is taken)";
    if (!client->may_control) what += ", read-only";
    log_client(*client, LogEvent::client_connected, what);
    clients_.emplace(client->number, std::move(client));
    counters_.clients = clients_.size();
  }
  // No accept due: the listening socket is not polled until one is, and connections wait in the
  // kernel's backlog meanwhile.
  const bool wanted = accept_tokens_ >= 1.0;
  if (wanted != listening_) {
    epoll_event event{};
    event.events = wanted ? std::uint32_t{EPOLLIN} : 0u;
    event.data.u64 = 0;
    epoll_ctl(epoll_fd_, EPOLL_CTL_MOD, listen_fd_, &event);
    listening_ = wanted;
    if (!wanted) ++counters_.accepts_delayed;
  }
}

void CommandServer::read_client(Client& client) {
  if (client.has_input() || must_wait(client)) return;
  std::array<char, kReadChunk> buffer{};
  const ssize_t n = recv(client.fd, buffer.data(), buffer.size(), MSG_DONTWAIT);
  if (n == 0) {
    // End of input: what was asked is still answered (`echo status | socat - UNIX:…` works),
    // then the connection closes, unless the client is watching.
    client.input_closed = true;
    update_interest(client);
    return;
  }
  if (n < 0) {
    if (errno == EAGAIN || errno == EINTR) return;
    return drop(client, std::strerror(errno));
  }
  client.in.assign(buffer.data(), static_cast<std::size_t>(n));
  client.in_pos = 0;
  serve_input(client);
  if (!client.closed) update_interest(client);
}

bool CommandServer::must_wait(const Client& client) const {
  return client.slots.size() >= settings_.max_pending_replies;
}

void CommandServer::serve_input(Client& client) {
  if (client.held && !must_wait(client)) {
    const std::string line = *client.held;
    client.held.reset();
    if (!handle_line(client, line, false)) client.held = line;
  }
  while (!client.closed && !client.held && !must_wait(client) && client.in_pos < client.in.size()) {
    // One line at a time, so that serving stops where the client must wait.
    const std::size_t newline = client.in.find('\n', client.in_pos);
    const std::size_t end = newline == std::string::npos ? client.in.size() : newline + 1;
    const std::span<const char> bytes(client.in.data() + client.in_pos, end - client.in_pos);
    client.in_pos = end;
    client.lines.feed(bytes, [&](std::string_view line, bool too_long) {
      client.active_s = now();
      if (!handle_line(client, line, too_long)) client.held = std::string(line);
    });
  }
  if (client.in_pos >= client.in.size()) {
    client.in.clear();
    client.in_pos = 0;
  }
}

bool CommandServer::handle_line(Client& client, std::string_view line, bool too_long) {
  ParseResult parsed;
  if (too_long) {
    parsed.error = CommandError::line_too_long;
  } else {
    parsed = parse_command_line(line);
    if (parsed.blank) return true;
  }
  ++counters_.lines;
  if (!parsed.command) {
    ++counters_.bad_lines;
    queue_text(client, parse_error_reply(parsed));
    return true;
  }
  const ParsedCommand& command = *parsed.command;
  // A slot freed since it connected: the connection is an ordinary one now.
  if (client.control_slot && ordinary_clients() < settings_.max_clients) client.control_slot = false;
  if (changes_state(command.verb) && !client.may_control) {
    ++counters_.not_allowed;
    queue_text(client, not_allowed_reply(command.verb, "this connection is read-only (its user is not in the group " +
                                                           settings_.control_group +
                                                           ", socket.control_group); status, watch and help only"));
    return true;
  }
  if (client.control_slot && !allowed_in_control_slot(command.verb)) {
    ++counters_.not_allowed;
    queue_text(client, not_allowed_reply(command.verb, "all " + std::to_string(settings_.max_clients) +
                                                           " client slots are taken; this connection has a control "
                                                           "slot, for stop, open, status and help only"));
    return true;
  }
  switch (command.verb) {
    case Verb::help: queue_text(client, help_reply()); return true;
    case Verb::status:
      queue_text(client, command.json ? status_json_reply(telemetry_, report_, counters_, settings_.operator_limits)
                                      : status_reply(telemetry_));
      return true;
    case Verb::watch:
      client.watching = true;
      queue_text(client, watch_reply());
      return true;
    default: break;
  }
  if (!control_running_) {
    OperatorReply r;
    r.verb = command.verb;
    r.ok = false;
    r.error = CommandError::not_ready;
    queue_text(client, operator_reply(r));
    return true;
  }
  // No more in flight than the reply queue holds, so the control thread never has to drop a
  // reply (which would leave its client waiting for ever); the last few are kept for stop and
  // open. A command that finds no room waits, and its client with it, until a reply makes room.
  const bool control = command.verb == Verb::stop || command.verb == Verb::open;
  const std::size_t room = settings_.max_requests_in_flight - (control ? 0 : settings_.stop_open_reserve);
  if (request_client_.size() >= room) return false;
  const std::uint64_t id = next_request_++;
  if (!queues_.requests.try_push(OperatorRequest{id, command.verb, command.steps})) {
    ++counters_.busy;
    queue_text(client, busy_reply(command.verb));
    return true;
  }
  request_client_.emplace(id, client.number);
  client.slots.push_back(Client::Slot{id, false, {}});
  return true;
}

void CommandServer::queue_text(Client& client, std::string text) {
  client.slots.push_back(Client::Slot{0, true, std::move(text)});
  flush(client);
}

void CommandServer::drain_control_queues() {
  while (const auto reply = queues_.replies.try_pop()) {
    const auto owner = request_client_.find(reply->id);
    if (owner == request_client_.end()) continue;
    const std::uint64_t number = owner->second;
    request_client_.erase(owner);
    const auto it = clients_.find(number);
    if (it == clients_.end() || it->second->closed) continue;  // the client left before its reply
    for (Client::Slot& slot : it->second->slots) {
      if (!slot.ready && slot.request == reply->id) {
        slot.text = operator_reply(*reply);
        slot.ready = true;
        break;
      }
    }
  }
  while (const auto report = queues_.reports.try_pop()) report_ = *report;
  while (const auto telemetry = queues_.telemetry.try_pop()) {
    telemetry_ = *telemetry;
    has_telemetry_ = true;
    if (observer_) observer_(telemetry_);
    std::string line;
    for (auto& [number, client] : clients_) {
      if (!client->watching || client->closed) continue;
      if (line.empty()) line = watch_line(telemetry_);
      if (client->unsent() + line.size() > settings_.max_output_bytes) {
        ++counters_.watch_lines_dropped;
        continue;
      }
      client->out += line;
    }
  }
}

void CommandServer::answer(std::uint64_t request_id, std::string text) {
  const auto owner = request_client_.find(request_id);
  if (owner == request_client_.end()) return;
  const std::uint64_t number = owner->second;
  request_client_.erase(owner);
  const auto it = clients_.find(number);
  if (it == clients_.end() || it->second->closed) return;
  for (Client::Slot& slot : it->second->slots) {
    if (!slot.ready && slot.request == request_id) {
      slot.text = std::move(text);
      slot.ready = true;
      break;
    }
  }
  flush(*it->second);
}

void CommandServer::flush(Client& client) {
  // Replies leave in command order: a ready one behind one still waiting waits too, and one that
  // does not fit the output buffer waits for the client to read (its commands wait meanwhile).
  while (!client.slots.empty() && client.slots.front().ready) {
    std::string& text = client.slots.front().text;
    if (client.unsent() > 0 && client.unsent() + text.size() > settings_.max_output_bytes) break;
    client.out += text;
    client.slots.pop_front();
  }
  while (client.unsent() > 0) {
    const ssize_t n = send(client.fd, client.out.data() + client.sent, client.unsent(), MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n < 0) {
      if (errno == EAGAIN || errno == EINTR) break;
      return drop(client, std::strerror(errno));
    }
    client.sent += static_cast<std::size_t>(n);
    if (n > 0) client.active_s = now();
  }
  if (client.sent == client.out.size()) {
    client.out.clear();
    client.sent = 0;
  } else if (client.sent > settings_.max_output_bytes / 2) {
    client.out.erase(0, client.sent);
    client.sent = 0;
  }
}

void CommandServer::update_interest(Client& client) {
  // Read only what can be served: nothing while earlier lines wait or the client's replies are
  // not taken. Level-triggered, so what the kernel holds is seen once reading resumes.
  const bool reading = !client.input_closed && !client.has_input() && !must_wait(client);
  if (reading == client.reading) return;
  epoll_event event{};
  event.events = reading ? std::uint32_t{EPOLLIN} : 0u;  // hang-ups and errors are reported either way
  event.data.u64 = client.number;
  epoll_ctl(epoll_fd_, EPOLL_CTL_MOD, client.fd, &event);
  client.reading = reading;
}

void CommandServer::drop_idle(Client& client, double now_s) {
  // A watcher that has taken every line sent is keeping up, even when none came for a while (the
  // hand's links not up yet); a reply the control thread still owes is no idleness either.
  if ((client.watching && client.unsent() == 0 && client.slots.empty()) || client.awaits_control()) {
    client.active_s = now_s;
    return;
  }
  const double limit_s = client.control_slot ? settings_.control_idle_timeout_s : settings_.idle_timeout_s;
  if (now_s - client.active_s < limit_s) return;
  const bool owed = client.unsent() > 0 || !client.slots.empty();
  if (owed) ++counters_.slow_clients_dropped;
  drop(client,
       "idle for " + seconds(limit_s) + " s" + (owed ? ", not reading what it was sent" : "") + " (" +
           (client.control_slot ? "a control slot's limit" : "socket.idle_timeout_s") + "): disconnected",
       DropCause::idle);
}

void CommandServer::drop(Client& client, const std::string& reason, DropCause cause) {
  if (client.closed) return;
  client.closed = true;
  if (cause == DropCause::idle) ++counters_.idle_clients_dropped;
  epoll_ctl(epoll_fd_, EPOLL_CTL_DEL, client.fd, nullptr);
  close(client.fd);
  log_client(client, cause == DropCause::left ? LogEvent::client_left : LogEvent::client_dropped, reason);
}

void CommandServer::log_client(const Client& client, LogEvent event, const std::string& what) {
  const bool connected = event == LogEvent::client_connected;
  const double t = now();
  LogWindow& w = log_window_;
  if (w.start_s && t - *w.start_s >= settings_.log_window_s) log_summary(true);
  if (!w.start_s) w.start_s = t;
  (connected ? w.connected : w.left) += 1;
  if (w.lines >= settings_.log_lines_per_window) {
    ++w.suppressed;
    ++counters_.log_lines_suppressed;
    const std::string who = client.credentials
                                ? "uid " + std::to_string(client.credentials->uid) +
                                      (client.credentials->user.empty() ? "" : " (" + client.credentials->user + ")")
                                : "unknown peers";
    if (w.suppressed_by_peer.size() < kSummaryPeers || w.suppressed_by_peer.count(who)) ++w.suppressed_by_peer[who];
    return;
  }
  ++w.lines;
  if (!log_) return;
  const std::string line = "client " + std::to_string(client.number) + " " + what + ": " + client.peer;
  if (!client.credentials) return log_(event, line, {});
  const std::string pid = std::to_string(client.credentials->pid);
  const std::string uid = std::to_string(client.credentials->uid);
  const std::array<LogField, 3> fields{{{"PEER_PID", pid}, {"PEER_UID", uid}, {"PEER_USER", client.credentials->user}}};
  log_(event, line, std::span<const LogField>(fields.data(), client.credentials->user.empty() ? 2 : 3));
}

void CommandServer::log_summary(bool window_over) {
  LogWindow& w = log_window_;
  if (!w.start_s) return;
  if (!window_over && now() - *w.start_s < settings_.log_window_s) return;
  if (w.suppressed > 0 && log_) {
    std::string line = std::to_string(w.connected) + " connections and " + std::to_string(w.left) +
                       " disconnections in the last " + seconds(settings_.log_window_s) + " s; " +
                       std::to_string(w.suppressed) + " of their lines not logged one by one (";
    bool first = true;
    for (const auto& [who, count] : w.suppressed_by_peer) {
      line += (first ? "" : ", ") + who + ": " + std::to_string(count);
      first = false;
    }
    line += ")";
    log_(LogEvent::client_lines_summarised, line, {});
  }
  w = LogWindow{};
}

void CommandServer::remove_closed() {
  for (auto it = clients_.begin(); it != clients_.end();) {
    it = it->second->closed ? clients_.erase(it) : std::next(it);
  }
  counters_.clients = clients_.size();
}

}  // namespace sdh::daemon
