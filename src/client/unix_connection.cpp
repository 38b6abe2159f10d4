// SPDX-License-Identifier: Apache-2.0
#include "unix_connection.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <utility>

namespace sdh::client {

namespace {

std::string reason(int error_number) { return std::strerror(error_number); }

/// Where to look next, by what went wrong.
const char* hint(int error_number) {
  if (error_number == EACCES || error_number == EPERM) {
    return "(the socket is for its group only: socket.group in the daemon's configuration)";
  }
  return "(is sdh-teleopd running? systemctl status sdh-teleopd)";
}

}  // namespace

UnixConnection::Opened UnixConnection::connect(const std::string& path) {
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof address.sun_path) {
    return {std::nullopt, "cannot connect to the daemon's socket '" + path + "': a socket path must have 1 to " +
                              std::to_string(sizeof address.sun_path - 1) + " bytes"};
  }
  std::memcpy(address.sun_path, path.c_str(), path.size() + 1);

  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return {std::nullopt, "cannot create a Unix socket: " + reason(errno)};
  // Blocking connect: on a Unix socket it succeeds or fails at once (ECONNREFUSED, ENOENT,
  // EACCES), except for a full listen backlog, which is worth waiting out.
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    const int error_number = errno;
    ::close(fd);
    return {std::nullopt,
            "cannot connect to the daemon's socket " + path + ": " + reason(error_number) + " " + hint(error_number)};
  }
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
  return {UnixConnection(fd), ""};
}

UnixConnection::UnixConnection(UnixConnection&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

UnixConnection& UnixConnection::operator=(UnixConnection&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

UnixConnection::~UnixConnection() {
  if (fd_ >= 0) ::close(fd_);
}

bool UnixConnection::send_all(std::string_view bytes, double timeout_s, std::string& error) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!bytes.empty()) {
    // MSG_NOSIGNAL: a daemon that went away is an error to report, not a SIGPIPE.
    const ssize_t n = ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL);
    if (n > 0) {
      bytes.remove_prefix(static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno != EAGAIN) {
      error = "the connection to the daemon failed while sending: " + reason(errno);
      return false;
    }
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      error = "the daemon does not read its commands (its socket buffer stayed full)";
      return false;
    }
    pollfd p{fd_, POLLOUT, 0};
    ::poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 1000)));
  }
  return true;
}

UnixConnection::ReadResult UnixConnection::read_some(char* buffer, std::size_t size) {
  for (;;) {
    const ssize_t n = ::recv(fd_, buffer, size, 0);
    if (n > 0) return {ReadStatus::data, static_cast<std::size_t>(n), ""};
    if (n == 0) return {ReadStatus::closed, 0, ""};
    if (errno == EINTR) continue;
    if (errno == EAGAIN) return {ReadStatus::nothing, 0, ""};
    // A reset is the daemon going away as much as an orderly close is.
    if (errno == ECONNRESET) return {ReadStatus::closed, 0, ""};
    return {ReadStatus::failed, 0, "reading from the daemon failed: " + reason(errno)};
  }
}

}  // namespace sdh::client
