// SPDX-License-Identifier: Apache-2.0
#include "sdh/link/tcp_channel.hpp"

#include "monotonic_clock.hpp"

#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <utility>

namespace sdh::link {

TcpByteChannel::Opened TcpByteChannel::resolve(const std::string& host, std::uint16_t port, Timing timing) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  const std::string service = std::to_string(port);
  const int status = ::getaddrinfo(host.c_str(), service.c_str(), &hints, &found);
  if (status != 0 || found == nullptr) {
    return {std::nullopt, "TCP " + host + ":" + service + ": cannot resolve the address: " + ::gai_strerror(status)};
  }
  sockaddr_storage address{};
  const socklen_t length = found->ai_addrlen;
  std::memcpy(&address, found->ai_addr, length);
  ::freeaddrinfo(found);
  return {TcpByteChannel(address, length, timing), {}};
}

TcpByteChannel::TcpByteChannel(const sockaddr_storage& address, socklen_t length, Timing timing)
    : address_(address), address_length_(length), timing_(timing), retry_s_(timing.first_retry_s) {}

TcpByteChannel::TcpByteChannel(TcpByteChannel&& other) noexcept
    : address_(other.address_),
      address_length_(other.address_length_),
      timing_(other.timing_),
      fd_(std::exchange(other.fd_, -1)),
      state_(other.state_),
      next_attempt_s_(other.next_attempt_s_),
      connect_started_s_(other.connect_started_s_),
      retry_s_(other.retry_s_),
      rx_(other.rx_),
      tx_(other.tx_),
      counters_(other.counters_) {}

TcpByteChannel::~TcpByteChannel() {
  if (fd_ >= 0) ::close(fd_);
}

std::size_t TcpByteChannel::send(std::span<const std::uint8_t> bytes) {
  return state_ == State::connected ? tx_.push(bytes) : 0;
}

void TcpByteChannel::service() {
  const double now_s = monotonic_s();
  if (state_ == State::waiting && now_s >= next_attempt_s_) start_connect(now_s);
  if (state_ == State::connecting) finish_connect(now_s);
  if (state_ == State::connected) transfer();
}

void TcpByteChannel::start_connect(double now_s) {
  fd_ = ::socket(address_.ss_family, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) return fail(now_s, errno);
  // Requests are a few bytes each and a reply is awaited before the next: Nagle would delay
  // every one of them.
  const int on = 1;
  ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &on, sizeof on);
  connect_started_s_ = now_s;
  if (::connect(fd_, reinterpret_cast<const sockaddr*>(&address_), address_length_) == 0) {
    state_ = State::connected;
    ++counters_.connects;
    retry_s_ = timing_.first_retry_s;
  } else if (errno == EINPROGRESS) {
    state_ = State::connecting;
  } else {
    fail(now_s, errno);
  }
}

void TcpByteChannel::finish_connect(double now_s) {
  pollfd p{fd_, POLLOUT, 0};
  if (::poll(&p, 1, 0) == 0) {
    if (now_s - connect_started_s_ >= timing_.connect_timeout_s) fail(now_s, ETIMEDOUT);
    return;
  }
  int error = 0;
  socklen_t length = sizeof error;
  ::getsockopt(fd_, SOL_SOCKET, SO_ERROR, &error, &length);
  if (error != 0) return fail(now_s, error);
  state_ = State::connected;
  ++counters_.connects;
  retry_s_ = timing_.first_retry_s;
}

void TcpByteChannel::fail(double now_s, int error) {
  if (state_ == State::connected) {
    ++counters_.disconnects;
  } else {
    ++counters_.connect_failures;
  }
  counters_.last_errno = error;
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  state_ = State::waiting;
  next_attempt_s_ = now_s + retry_s_;
  retry_s_ = std::min(2 * retry_s_, timing_.max_retry_s);
  // What was queued belonged to the old connection; the protocol layers resynchronise.
  rx_.clear();
  tx_.clear();
}

void TcpByteChannel::transfer() {
  std::array<std::uint8_t, 1024> chunk;
  while (rx_.free_space() > 0) {
    const ssize_t n = ::recv(fd_, chunk.data(), std::min(chunk.size(), rx_.free_space()), MSG_DONTWAIT);
    if (n > 0) {
      rx_.push(std::span(chunk).first(static_cast<std::size_t>(n)));
      counters_.bytes_received += static_cast<std::uint64_t>(n);
      continue;
    }
    if (n == 0) return fail(monotonic_s(), ECONNRESET);  // the far end closed
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) break;
    return fail(monotonic_s(), errno);
  }
  if (rx_.free_space() == 0) ++counters_.receive_overflow_stalls;

  while (!tx_.empty()) {
    const std::size_t n = tx_.peek(chunk);
    const ssize_t sent = ::send(fd_, chunk.data(), n, MSG_DONTWAIT | MSG_NOSIGNAL);
    if (sent > 0) {
      tx_.drop(static_cast<std::size_t>(sent));
      counters_.bytes_sent += static_cast<std::uint64_t>(sent);
      continue;
    }
    if (sent < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) break;
    return fail(monotonic_s(), sent < 0 ? errno : ECONNRESET);
  }
}

}  // namespace sdh::link
