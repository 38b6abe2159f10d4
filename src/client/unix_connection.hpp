// SPDX-License-Identifier: Apache-2.0
#pragma once
// The client's end of the daemon's command socket: connect to a Unix stream socket by path,
// write whole lines, read what has arrived. Non-blocking underneath, so the caller's poll loop
// decides how long anything may take.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace sdh::client {

/// Where the daemon listens unless the configuration moves it (README, "The command socket").
constexpr const char* kDefaultSocketPath = "/run/sdh-teleop/command.sock";

class UnixConnection {
 public:
  struct Opened;
  /// Connects to the socket at `path`. On failure the error names the path and the system's
  /// reason and says where to look.
  static Opened connect(const std::string& path);

  UnixConnection(UnixConnection&& other) noexcept;
  UnixConnection& operator=(UnixConnection&& other) noexcept;
  UnixConnection(const UnixConnection&) = delete;
  UnixConnection& operator=(const UnixConnection&) = delete;
  ~UnixConnection();

  int fd() const { return fd_; }

  /// Writes all of `bytes`, waiting at most `timeout_s` for room in the socket buffer. False
  /// when the daemon has gone or does not read: `error` says which.
  bool send_all(std::string_view bytes, double timeout_s, std::string& error);

  enum class ReadStatus : unsigned char { data, nothing, closed, failed };
  struct ReadResult {
    ReadStatus status = ReadStatus::nothing;
    std::size_t bytes = 0;
    std::string error;  ///< failed only
  };
  /// Reads what has arrived into `buffer`, without waiting.
  ReadResult read_some(char* buffer, std::size_t size);

 private:
  explicit UnixConnection(int fd) : fd_(fd) {}
  int fd_ = -1;
};

struct UnixConnection::Opened {
  std::optional<UnixConnection> connection;
  std::string error;
};

}  // namespace sdh::client
