// SPDX-License-Identifier: Apache-2.0
#include "sdh/sim/truth_socket.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>

namespace sdh::sim {
namespace {

constexpr int kBacklog = 8;

std::string system_error(const std::string& what, const std::string& path) {
  return what + " " + path + ": " + std::strerror(errno);
}

/// Whether a process listens on the socket file at `address`: a connect that is refused means
/// the file is left over from one that has gone.
bool someone_listens(const sockaddr_un& address) {
  const int probe = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (probe < 0) return false;
  const bool connected = ::connect(probe, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0;
  ::close(probe);
  return connected;
}

}  // namespace

TruthSocket::Opened TruthSocket::open(const std::string& path) {
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof address.sun_path) {
    return {std::nullopt, "truth socket path '" + path + "' is empty or longer than " +
                              std::to_string(sizeof address.sun_path - 1) + " bytes"};
  }
  std::memcpy(address.sun_path, path.c_str(), path.size() + 1);

  struct stat existing {};
  if (::lstat(path.c_str(), &existing) == 0) {
    if (!S_ISSOCK(existing.st_mode)) {
      return {std::nullopt, "truth socket " + path + " exists and is not a socket"};
    }
    if (someone_listens(address)) {
      return {std::nullopt, "truth socket " + path + " is in use by another process"};
    }
    if (::unlink(path.c_str()) != 0) {
      return {std::nullopt, system_error("cannot remove the stale truth socket", path)};
    }
  }

  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) return {std::nullopt, system_error("cannot make the truth socket", path)};
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0 || ::listen(fd, kBacklog) != 0) {
    std::string error = system_error("cannot listen on the truth socket", path);
    ::close(fd);
    return {std::nullopt, error};
  }
  return {TruthSocket(fd, path), ""};
}

TruthSocket::TruthSocket(TruthSocket&& other) noexcept
    : listen_fd_(other.listen_fd_),
      path_(std::move(other.path_)),
      readers_(std::move(other.readers_)),
      counters_(other.counters_) {
  other.listen_fd_ = -1;
  other.path_.clear();
  other.readers_.clear();
}

TruthSocket::~TruthSocket() {
  for (const Reader& reader : readers_) ::close(reader.fd);
  if (listen_fd_ >= 0) {
    ::close(listen_fd_);
    ::unlink(path_.c_str());
  }
}

void TruthSocket::wait(int timeout_ms) {
  std::array<pollfd, 1 + kMaxReaders> fds{};
  fds[0] = {listen_fd_, POLLIN, 0};
  for (std::size_t i = 0; i < readers_.size(); ++i) {
    const short events = static_cast<short>(POLLIN | (readers_[i].unsent.empty() ? 0 : POLLOUT));
    fds[1 + i] = {readers_[i].fd, events, 0};
  }
  ::poll(fds.data(), 1 + readers_.size(), timeout_ms);
}

void TruthSocket::wait_and_service(int timeout_ms) {
  wait(timeout_ms);
  // Backwards, so that closing one does not move the ones still to be looked at.
  for (std::size_t i = readers_.size(); i-- > 0;) {
    if (!drain(readers_[i]) || !send_unsent(readers_[i])) close_reader(i);
  }
  accept_waiting();
}

void TruthSocket::finish(int timeout_ms) {
  const auto waiting = [this] {
    return std::any_of(readers_.begin(), readers_.end(), [](const Reader& r) { return !r.unsent.empty(); });
  };
  // poll() in slices, so that the deadline holds however often a reader takes a little.
  constexpr int kSlice_ms = 10;
  for (int waited_ms = 0; waiting() && waited_ms < timeout_ms; waited_ms += kSlice_ms) {
    wait(kSlice_ms);
    for (std::size_t i = readers_.size(); i-- > 0;) {
      if (!send_unsent(readers_[i])) close_reader(i);
    }
  }
}

void TruthSocket::accept_waiting() {
  for (;;) {
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return;  // EAGAIN: nobody else waiting (other errors: try again next time)
    if (readers_.size() >= kMaxReaders) {
      ::close(fd);
      ++counters_.readers_refused;
      continue;
    }
    readers_.push_back({fd, {}});
    ++counters_.readers_accepted;
  }
}

bool TruthSocket::drain(Reader& reader) {
  // Bounded, so that a reader that floods cannot hold the writer here; the rest waits.
  std::array<char, 4096> discard{};
  for (int chunk = 0; chunk < 16; ++chunk) {
    const ssize_t n = ::recv(reader.fd, discard.data(), discard.size(), MSG_DONTWAIT);
    if (n > 0) continue;
    if (n == 0) return false;  // hung up
    return errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR;
  }
  return true;
}

bool TruthSocket::send_some(Reader& reader, std::string_view bytes, std::size_t& sent) {
  sent = 0;
  while (sent < bytes.size()) {
    // MSG_NOSIGNAL: a reader that has gone is an EPIPE here, not a SIGPIPE for the process.
    const ssize_t n = ::send(reader.fd, bytes.data() + sent, bytes.size() - sent, MSG_DONTWAIT | MSG_NOSIGNAL);
    if (n > 0) {
      sent += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    return n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK);
  }
  return true;
}

bool TruthSocket::send_unsent(Reader& reader) {
  if (reader.unsent.empty()) return true;
  std::size_t sent = 0;
  if (!send_some(reader, reader.unsent, sent)) return false;
  reader.unsent.erase(0, sent);
  return true;
}

void TruthSocket::broadcast(std::string_view lines) {
  const auto count = static_cast<std::uint64_t>(std::count(lines.begin(), lines.end(), '\n'));
  for (std::size_t i = readers_.size(); i-- > 0;) {
    Reader& reader = readers_[i];
    if (!send_unsent(reader)) {
      close_reader(i);
      continue;
    }
    if (!reader.unsent.empty()) {
      counters_.lines_dropped += count;
      continue;
    }
    std::size_t sent = 0;
    if (!send_some(reader, lines, sent)) {
      close_reader(i);
      continue;
    }
    if (sent == 0) {
      counters_.lines_dropped += count;
      continue;
    }
    // Taken in part: the rest goes before anything else, so the reader never sees part of a line.
    reader.unsent.assign(lines.substr(sent));
    counters_.lines_sent += count;
  }
}

void TruthSocket::close_reader(std::size_t index) {
  ::close(readers_[index].fd);
  readers_.erase(readers_.begin() + static_cast<std::ptrdiff_t>(index));
  ++counters_.readers_gone;
}

}  // namespace sdh::sim
