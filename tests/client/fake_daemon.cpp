// SPDX-License-Identifier: Apache-2.0
#include "fake_daemon.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace sdh::client::test {

namespace {

using Clock = std::chrono::steady_clock;
/// Far longer than any step takes, short enough that a broken client fails the test quickly.
constexpr std::chrono::seconds kStepDeadline{10};

int bound_socket(const std::string& path) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  if (fd < 0 || path.size() >= sizeof address.sun_path) {
    throw std::runtime_error("cannot make a socket at " + path);
  }
  std::memcpy(address.sun_path, path.c_str(), path.size() + 1);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    throw std::runtime_error("cannot bind " + path + ": " + std::strerror(errno));
  }
  return fd;
}

/// Waits until `fd` is readable; false at the deadline.
bool readable(int fd, Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
  if (left.count() <= 0) return false;
  pollfd p{fd, POLLIN, 0};
  return ::poll(&p, 1, static_cast<int>(left.count())) > 0;
}

/// Lines from the client's side of the connection.
class LineReader {
 public:
  explicit LineReader(int fd) : fd_(fd) {}
  enum class Status : unsigned char { line, closed, timed_out };
  Status next(std::string& line) {
    const auto deadline = Clock::now() + kStepDeadline;
    for (;;) {
      const std::size_t newline = buffer_.find('\n');
      if (newline != std::string::npos) {
        line = buffer_.substr(0, newline);
        buffer_.erase(0, newline + 1);
        return Status::line;
      }
      if (!readable(fd_, deadline)) return Status::timed_out;
      char chunk[512];
      const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
      if (n <= 0) return Status::closed;
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }

 private:
  int fd_;
  std::string buffer_;
};

}  // namespace

FakeDaemon::Script& FakeDaemon::Script::expect(std::string line) {
  steps_.push_back({Kind::expect, std::move(line)});
  return *this;
}
FakeDaemon::Script& FakeDaemon::Script::send(std::string bytes) {
  steps_.push_back({Kind::send, std::move(bytes)});
  return *this;
}
FakeDaemon::Script& FakeDaemon::Script::hang_up() {
  steps_.push_back({Kind::hang_up, ""});
  return *this;
}
FakeDaemon::Script& FakeDaemon::Script::wait_for_hang_up() {
  steps_.push_back({Kind::wait_for_hang_up, ""});
  return *this;
}

FakeDaemon::FakeDaemon(Script script)
    : script_(std::move(script)), directory_(make_temporary_directory()), socket_path_(directory_ + "/command.sock") {
  const int listen_fd = bound_socket(socket_path_);
  ::listen(listen_fd, 4);
  // Listening before the constructor returns: the client may connect at once.
  thread_ = std::thread([this, listen_fd] {
    play(listen_fd);
    ::close(listen_fd);
  });
}

FakeDaemon::~FakeDaemon() {
  join();
  remove_temporary_directory(directory_);
}

void FakeDaemon::join() {
  if (thread_.joinable()) thread_.join();
}

void FakeDaemon::play(int listen_fd) {
  if (!readable(listen_fd, Clock::now() + kStepDeadline)) {
    problems_.push_back("no client connected");
    return;
  }
  int fd = ::accept4(listen_fd, nullptr, nullptr, SOCK_CLOEXEC);
  if (fd < 0) {
    problems_.push_back(std::string("accept failed: ") + std::strerror(errno));
    return;
  }
  LineReader reader(fd);
  for (const Script::Step& step : script_.steps_) {
    if (fd < 0) {
      problems_.push_back("the script goes on after hanging up");
      return;
    }
    std::string line;
    switch (step.kind) {
      case Script::Kind::expect: {
        const LineReader::Status s = reader.next(line);
        if (s != LineReader::Status::line) {
          problems_.push_back((s == LineReader::Status::closed ? "the client hung up" : "no request in time") +
                              std::string(" while '") + step.text + "' was expected");
          ::close(fd);
          return;
        }
        requests_.push_back(line);
        if (line != step.text) problems_.push_back("expected '" + step.text + "', got '" + line + "'");
        break;
      }
      case Script::Kind::send:
        if (::send(fd, step.text.data(), step.text.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(step.text.size())) {
          problems_.push_back("could not send '" + step.text + "'");
        }
        break;
      case Script::Kind::hang_up:
        ::close(fd);
        fd = -1;
        break;
      case Script::Kind::wait_for_hang_up: {
        LineReader::Status s;
        while ((s = reader.next(line)) == LineReader::Status::line) requests_.push_back(line);
        if (s == LineReader::Status::timed_out) problems_.push_back("the client did not hang up in time");
        break;
      }
    }
  }
  if (fd >= 0) ::close(fd);
}

RefusingSocket::RefusingSocket()
    : directory_(make_temporary_directory()),
      socket_path_(directory_ + "/command.sock"),
      fd_(bound_socket(socket_path_)) {}

RefusingSocket::~RefusingSocket() {
  ::close(fd_);
  remove_temporary_directory(directory_);
}

std::string make_temporary_directory() {
  std::string pattern = (std::filesystem::temp_directory_path() / "sdh-client-XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr) {
    throw std::runtime_error("mkdtemp failed: " + std::string(std::strerror(errno)));
  }
  return pattern;
}

void remove_temporary_directory(const std::string& directory) {
  std::error_code ignored;
  std::filesystem::remove_all(directory, ignored);
}

}  // namespace sdh::client::test
