// SPDX-License-Identifier: Apache-2.0
#include "sdh/sim/tcp_listen_channel.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <utility>

namespace sdh::sim {

TcpListenChannel::Opened TcpListenChannel::open(std::uint16_t port, const std::string& address) {
  const std::string where = address + ":" + std::to_string(port);
  sockaddr_in local{};
  local.sin_family = AF_INET;
  local.sin_port = htons(port);
  if (inet_pton(AF_INET, address.c_str(), &local.sin_addr) != 1) return {std::nullopt, where + ": not an IPv4 address"};
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) return {std::nullopt, where + ": socket: " + std::strerror(errno)};
  // The emulator is restarted often; a previous run's connections in TIME_WAIT must not block it.
  const int on = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &on, sizeof on);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0 || ::listen(fd, 1) != 0) {
    const std::string error = where + ": " + std::strerror(errno) +
                              (port < 1024 ? " (ports below 1024 need root; the emulator defaults to 2323)" : "");
    ::close(fd);
    return {std::nullopt, error};
  }
  sockaddr_in bound{};
  socklen_t length = sizeof bound;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &length);
  return {TcpListenChannel(fd, ntohs(bound.sin_port)), ""};
}

TcpListenChannel::TcpListenChannel(TcpListenChannel&& other) noexcept
    : listen_fd_(std::exchange(other.listen_fd_, -1)),
      client_fd_(std::exchange(other.client_fd_, -1)),
      port_(other.port_),
      rx_(other.rx_),
      tx_(other.tx_),
      counters_(other.counters_) {}

TcpListenChannel::~TcpListenChannel() {
  if (client_fd_ >= 0) ::close(client_fd_);
  if (listen_fd_ >= 0) ::close(listen_fd_);
}

std::size_t TcpListenChannel::send(std::span<const std::uint8_t> bytes) { return connected() ? tx_.push(bytes) : 0; }

void TcpListenChannel::service() {
  accept_waiting();
  if (connected()) transfer();
}

void TcpListenChannel::accept_waiting() {
  for (;;) {
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) {
      if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) counters_.last_errno = errno;
      return;
    }
    if (client_fd_ >= 0) {
      ::close(client_fd_);
      ++counters_.replaced;
    }
    // Replies are small and latency matters more than segment count.
    const int on = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &on, sizeof on);
    client_fd_ = fd;
    tx_.clear();
    ++counters_.accepted;
  }
}

void TcpListenChannel::drop_client(int error) {
  ::close(client_fd_);
  client_fd_ = -1;
  tx_.clear();
  counters_.last_errno = error;
  ++counters_.disconnects;
}

void TcpListenChannel::transfer() {
  std::array<std::uint8_t, 1024> chunk{};
  while (!tx_.empty()) {
    const std::size_t n = tx_.peek(chunk);
    const ssize_t sent = ::send(client_fd_, chunk.data(), n, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (sent < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) break;
      drop_client(errno);
      return;
    }
    tx_.drop(static_cast<std::size_t>(sent));
    counters_.bytes_sent += static_cast<std::uint64_t>(sent);
  }
  while (rx_.free_space() > 0) {
    const std::size_t room = std::min(chunk.size(), rx_.free_space());
    const ssize_t got = ::recv(client_fd_, chunk.data(), room, MSG_DONTWAIT);
    if (got == 0) {
      drop_client(0);
      return;
    }
    if (got < 0) {
      if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) drop_client(errno);
      return;
    }
    rx_.push(std::span(chunk).first(static_cast<std::size_t>(got)));
    counters_.bytes_received += static_cast<std::uint64_t>(got);
  }
}

}  // namespace sdh::sim
