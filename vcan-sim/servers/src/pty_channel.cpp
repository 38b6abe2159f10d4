// SPDX-License-Identifier: Apache-2.0
#include "sdh/sim/pty_channel.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <utility>

namespace sdh::sim {

namespace {

/// Raw bytes both ways: the protocols are binary, and a line discipline would echo, translate
/// CR and LF, and take XON/XOFF for itself.
int make_raw(int fd) {
  termios t{};
  if (::tcgetattr(fd, &t) != 0) return errno;
  ::cfmakeraw(&t);
  return ::tcsetattr(fd, TCSANOW, &t) == 0 ? 0 : errno;
}

}  // namespace

PtyChannel::Opened PtyChannel::open(const std::string& link_path) {
  const std::string where = "pseudo-terminal link " + link_path + ": ";
  struct stat st {};
  if (::lstat(link_path.c_str(), &st) == 0 && !S_ISLNK(st.st_mode)) {
    return {std::nullopt, where + "something other than a symbolic link is there; not replaced"};
  }
  PtyChannel channel(link_path);
  if (const int error = channel.make_terminal(); error != 0) return {std::nullopt, where + std::strerror(error)};
  return {std::move(channel), ""};
}

PtyChannel::PtyChannel(const std::string& link_path) : link_path_(link_path), staging_path_(link_path + ".new") {}

PtyChannel::PtyChannel(PtyChannel&& other) noexcept
    : link_path_(std::move(other.link_path_)),
      staging_path_(std::move(other.staging_path_)),
      master_fd_(std::exchange(other.master_fd_, -1)),
      slave_path_(other.slave_path_),
      peer_(other.peer_),
      rx_(other.rx_),
      tx_(other.tx_),
      counters_(other.counters_) {}

PtyChannel::~PtyChannel() {
  if (master_fd_ < 0) return;
  ::close(master_fd_);
  ::unlink(link_path_.c_str());
}

int PtyChannel::make_terminal() {
  const int fd = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return errno;
  const auto give_up = [fd](int error) {
    ::close(fd);
    return error;
  };
  if (::grantpt(fd) != 0 || ::unlockpt(fd) != 0) return give_up(errno);
  if (const int error = ::ptsname_r(fd, slave_path_.data(), slave_path_.size()); error != 0) return give_up(error);
  if (const int error = make_raw(fd); error != 0) return give_up(error);
  // Opening and closing the slave once leaves the master as a peer's leaving does (poll reports
  // POLLHUP until the slave is opened again), so "no peer" reads the same before the first peer
  // as after one. The slave keeps the raw mode set meanwhile, for a client that does not set it.
  const int slave = ::open(slave_path_.data(), O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (slave < 0) return give_up(errno);
  const int raw_error = make_raw(slave);
  ::close(slave);
  if (raw_error != 0) return give_up(raw_error);
  // Made aside and renamed over the old one, so the link is never missing nor half made.
  ::unlink(staging_path_.c_str());
  if (::symlink(slave_path_.data(), staging_path_.c_str()) != 0) return give_up(errno);
  if (::rename(staging_path_.c_str(), link_path_.c_str()) != 0) {
    const int error = errno;
    ::unlink(staging_path_.c_str());
    return give_up(error);
  }
  master_fd_ = fd;
  return 0;
}

std::size_t PtyChannel::send(std::span<const std::uint8_t> bytes) { return peer_ ? tx_.push(bytes) : 0; }

void PtyChannel::service() {
  if (master_fd_ < 0) return;
  pollfd p{master_fd_, POLLIN, 0};
  if (::poll(&p, 1, 0) < 0) return;  // EINTR: the next tick looks again
  // On a master, POLLHUP says that no program holds the slave open. Reading then gives EIO
  // until one opens it again: nobody there, not a fault.
  const bool peer = (p.revents & POLLHUP) == 0;
  if (!peer) {
    if (peer_) lose_peer();
    return;
  }
  if (!peer_) {
    peer_ = true;
    ++counters_.peer_opens;
  }
  transfer();
}

void PtyChannel::lose_peer() {
  peer_ = false;
  ++counters_.peer_closes;
  tx_.clear();
}

void PtyChannel::transfer() {
  std::array<std::uint8_t, 1024> chunk{};
  while (!tx_.empty()) {
    const std::size_t n = tx_.peek(chunk);
    const ssize_t written = ::write(master_fd_, chunk.data(), n);
    if (written < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) break;
      if (errno != EIO) counters_.last_errno = errno;  // EIO: the peer left since the poll
      lose_peer();
      return;
    }
    tx_.drop(static_cast<std::size_t>(written));
    counters_.bytes_sent += static_cast<std::uint64_t>(written);
  }
  while (rx_.free_space() > 0) {
    const ssize_t got = ::read(master_fd_, chunk.data(), std::min(chunk.size(), rx_.free_space()));
    if (got == 0) return;
    if (got < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return;
      if (errno != EIO) counters_.last_errno = errno;
      lose_peer();
      return;
    }
    rx_.push(std::span(chunk).first(static_cast<std::size_t>(got)));
    counters_.bytes_received += static_cast<std::uint64_t>(got);
  }
}

void PtyChannel::unplug() {
  if (master_fd_ < 0) return;
  ::close(master_fd_);
  master_fd_ = -1;
  ::unlink(link_path_.c_str());
  slave_path_[0] = '\0';
  ++counters_.unplugs;
  if (peer_) lose_peer();
  rx_.clear();
}

bool PtyChannel::plug() {
  if (master_fd_ >= 0) return true;
  if (const int error = make_terminal(); error != 0) {
    counters_.last_errno = error;
    return false;
  }
  return true;
}

}  // namespace sdh::sim
