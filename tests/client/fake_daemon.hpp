// SPDX-License-Identifier: Apache-2.0
#pragma once
// A scripted stand-in for sdh-teleopd's command socket, for the client's own end-to-end tests
// only. The real daemon is written alongside this client; these tests pin what the client sends
// and what it does with each kind of answer (err, a lost connection, garbage), which a real
// daemon cannot be made to produce on demand. It listens on a Unix socket in a fresh temporary
// directory, takes one connection, and plays its script: expect a request line, send bytes, hang
// up, or wait for the client to hang up. Every wait has a generous deadline.

#include <string>
#include <thread>
#include <vector>

namespace sdh::client::test {

class FakeDaemon {
 public:
  class Script {
   public:
    /// The next request must be this line (without its newline); it is recorded either way.
    Script& expect(std::string line);
    /// Writes these bytes as they are (replies and telemetry lines, with their newlines).
    Script& send(std::string bytes);
    /// Closes the connection at this point.
    Script& hang_up();
    /// Records any further requests until the client closes the connection.
    Script& wait_for_hang_up();

   private:
    friend class FakeDaemon;
    enum class Kind : unsigned char { expect, send, hang_up, wait_for_hang_up };
    struct Step {
      Kind kind;
      std::string text;
    };
    std::vector<Step> steps_;
  };

  explicit FakeDaemon(Script script);
  FakeDaemon(const FakeDaemon&) = delete;
  FakeDaemon& operator=(const FakeDaemon&) = delete;
  ~FakeDaemon();

  const std::string& socket_path() const { return socket_path_; }
  /// Waits for the script to end; then requests() and problems() are complete.
  void join();
  /// Every line the client sent, in order.
  const std::vector<std::string>& requests() const { return requests_; }
  /// What went differently from the script.
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  void play(int listen_fd);

  Script script_;
  std::string directory_;
  std::string socket_path_;
  std::vector<std::string> requests_;
  std::vector<std::string> problems_;
  std::thread thread_;
};

/// A socket path that is bound but not listening: connecting is refused (ECONNREFUSED).
class RefusingSocket {
 public:
  RefusingSocket();
  RefusingSocket(const RefusingSocket&) = delete;
  RefusingSocket& operator=(const RefusingSocket&) = delete;
  ~RefusingSocket();
  const std::string& socket_path() const { return socket_path_; }

 private:
  std::string directory_;
  std::string socket_path_;
  int fd_ = -1;
};

/// A fresh directory under the system's temporary directory, removed with its contents by
/// remove_temporary_directory().
std::string make_temporary_directory();
void remove_temporary_directory(const std::string& directory);

}  // namespace sdh::client::test
