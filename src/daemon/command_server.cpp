#include "command_server.hpp"

#include "peer_credentials.hpp"

#include <sys/epoll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <optional>

namespace sdh::daemon {

namespace {

/// Bytes read from one client per wake-up: a flooding client cannot starve the others.
constexpr std::size_t kReadChunk = 4096;

}  // namespace

struct CommandServer::Client {
  int fd = -1;
  std::uint64_t number = 0;
  std::string peer;                         ///< its credentials described, or why there are none
  std::optional<PeerCredentials> credentials;
  LineAssembler lines;
  /// Replies in the order their commands arrived; one waits for the control thread until ready.
  struct Slot {
    std::uint64_t request = 0;
    bool ready = false;
    std::string text;
  };
  std::deque<Slot> slots;
  std::string out;      ///< bytes to send; out[sent…) not yet sent
  std::size_t sent = 0;
  bool watching = false;
  bool input_closed = false;  ///< the client sent everything it will send
  bool closed = false;

  std::size_t unsent() const { return out.size() - sent; }
};

CommandServer::CommandServer(int listen_fd, ControlQueues& queues, const ServerSettings& settings,
                             Log log)
    : listen_fd_(listen_fd), queues_(queues), settings_(settings), log_(std::move(log)) {
  epoll_fd_ = epoll_create1(EPOLL_CLOEXEC);
  epoll_event event{};
  event.events = EPOLLIN;
  event.data.u64 = 0;  // 0 is the listening socket; clients are numbered from 1
  epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, listen_fd_, &event);
}

CommandServer::~CommandServer() {
  for (auto& [number, client] : clients_) close(client->fd);
  if (epoll_fd_ >= 0) close(epoll_fd_);
}

void CommandServer::poll(int timeout_ms) {
  std::array<epoll_event, 32> events{};
  const int n = epoll_wait(epoll_fd_, events.data(), static_cast<int>(events.size()), timeout_ms);
  for (int i = 0; i < n; ++i) {
    const std::uint64_t number = events[i].data.u64;
    if (number == 0) {
      accept_clients();
      continue;
    }
    const auto it = clients_.find(number);
    if (it == clients_.end() || it->second->closed) continue;
    if (events[i].events & EPOLLIN) read_client(*it->second);
    if (!it->second->closed && (events[i].events & (EPOLLHUP | EPOLLERR))) drop(*it->second, "disconnected");
  }
  drain_control_queues();
  for (auto& [number, client] : clients_) {
    if (client->closed) continue;
    flush(*client);
    if (client->input_closed && !client->watching && client->slots.empty() && client->unsent() == 0) {
      drop(*client, "disconnected");
    }
  }
  remove_closed();
}

void CommandServer::accept_clients() {
  for (;;) {
    const int fd = accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return;  // EAGAIN: all taken; anything else is the peer's problem, not ours
    ++counters_.connections;
    if (clients_.size() >= settings_.max_clients) {
      const std::string refusal = "err 9 too many clients (" + std::to_string(settings_.max_clients) + ")\n";
      (void)send(fd, refusal.data(), refusal.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
      close(fd);
      ++counters_.refused_connections;
      continue;
    }
    auto client = std::make_unique<Client>();
    client->fd = fd;
    client->number = next_client_++;
    PeerCredentialsResult peer = read_peer_credentials(fd);
    client->peer = peer.credentials ? describe(*peer.credentials) : peer.error;
    client->credentials = std::move(peer.credentials);
    epoll_event event{};
    event.events = EPOLLIN;
    event.data.u64 = client->number;
    epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, fd, &event);
    log_client(*client, "connected");
    clients_.emplace(client->number, std::move(client));
    counters_.clients = clients_.size();
  }
}

void CommandServer::read_client(Client& client) {
  std::array<char, kReadChunk> buffer{};
  const ssize_t n = recv(client.fd, buffer.data(), buffer.size(), MSG_DONTWAIT);
  if (n == 0) {
    // End of input: what was asked is still answered (`echo status | socat - UNIX:…` works),
    // then the connection closes, unless the client is watching.
    client.input_closed = true;
    epoll_ctl(epoll_fd_, EPOLL_CTL_DEL, client.fd, nullptr);
    return;
  }
  if (n < 0) {
    if (errno == EAGAIN || errno == EINTR) return;
    return drop(client, std::strerror(errno));
  }
  client.lines.feed(std::span<const char>(buffer.data(), static_cast<std::size_t>(n)),
                    [&](std::string_view line, bool too_long) {
                      if (!client.closed) handle_line(client, line, too_long);
                    });
}

void CommandServer::handle_line(Client& client, std::string_view line, bool too_long) {
  ++counters_.lines;
  if (too_many_slots(client)) return;
  ParseResult parsed;
  if (too_long) {
    parsed.error = CommandError::line_too_long;
  } else {
    parsed = parse_command_line(line);
    if (parsed.blank) return;
  }
  if (!parsed.command) {
    ++counters_.bad_lines;
    return queue_text(client, parse_error_reply(parsed));
  }
  const ParsedCommand& command = *parsed.command;
  switch (command.verb) {
    case Verb::help: return queue_text(client, help_reply());
    case Verb::status:
      return queue_text(client, command.json ? status_json_reply(telemetry_, report_, counters_) : status_reply(telemetry_));
    case Verb::watch:
      client.watching = true;
      return queue_text(client, watch_reply());
    default: break;
  }
  if (!control_running_) {
    OperatorReply r;
    r.verb = command.verb;
    r.ok = false;
    r.error = CommandError::not_ready;
    return queue_text(client, operator_reply(r));
  }
  const std::uint64_t id = next_request_++;
  // No more in flight than the reply queue holds, so the control thread never has to drop a
  // reply (which would leave its client waiting for ever).
  if (request_client_.size() >= ReplyQueue::capacity() ||
      !queues_.requests.try_push(OperatorRequest{id, command.verb, command.steps})) {
    ++counters_.busy;
    return queue_text(client, busy_reply(command.verb));
  }
  request_client_.emplace(id, client.number);
  client.slots.push_back(Client::Slot{id, false, {}});
}

void CommandServer::queue_text(Client& client, std::string text) {
  client.slots.push_back(Client::Slot{0, true, std::move(text)});
  flush(client);
}

bool CommandServer::too_many_slots(Client& client) {
  if (client.slots.size() < settings_.max_waiting_replies) return false;
  drop(client, "sent more commands than it read replies", DropCause::slow_reader);
  return true;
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

void CommandServer::flush(Client& client) {
  // Replies leave in command order: a ready one behind one still waiting waits too.
  while (!client.slots.empty() && client.slots.front().ready) {
    std::string& text = client.slots.front().text;
    if (client.unsent() + text.size() > settings_.max_output_bytes) return drop(client, "stopped reading its replies", DropCause::slow_reader);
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
  }
  if (client.sent == client.out.size()) {
    client.out.clear();
    client.sent = 0;
  } else if (client.sent > settings_.max_output_bytes / 2) {
    client.out.erase(0, client.sent);
    client.sent = 0;
  }
}

void CommandServer::drop(Client& client, const char* reason, DropCause cause) {
  if (client.closed) return;
  client.closed = true;
  if (cause == DropCause::slow_reader) ++counters_.slow_clients_dropped;
  epoll_ctl(epoll_fd_, EPOLL_CTL_DEL, client.fd, nullptr);
  close(client.fd);
  log_client(client, reason);
}

void CommandServer::log_client(const Client& client, const char* what) const {
  if (!log_) return;
  const std::string line = "client " + std::to_string(client.number) + " " + what + ": " + client.peer;
  if (!client.credentials) return log_(line, {});
  const std::string pid = std::to_string(client.credentials->pid);
  const std::string uid = std::to_string(client.credentials->uid);
  const std::array<LogField, 3> fields{{{"PEER_PID", pid}, {"PEER_UID", uid}, {"PEER_USER", client.credentials->user}}};
  log_(line, std::span<const LogField>(fields.data(), client.credentials->user.empty() ? 2 : 3));
}

void CommandServer::remove_closed() {
  for (auto it = clients_.begin(); it != clients_.end();) {
    it = it->second->closed ? clients_.erase(it) : std::next(it);
  }
  counters_.clients = clients_.size();
}

}  // namespace sdh::daemon
