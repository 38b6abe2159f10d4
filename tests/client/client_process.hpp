// SPDX-License-Identifier: Apache-2.0
#pragma once
// sdh-teleop run as a child process for the end-to-end tests: arguments and environment
// chosen by the test, stdin from /dev/null, stdout and stderr captured, its exit status.

#include <sys/types.h>
#include <functional>
#include <string>
#include <vector>

namespace sdh::client::test {

class ClientProcess {
 public:
  /// Starts the sdh-teleop binary with `args`. The environment is the test's without
  /// SDH_TELEOP_SOCKET, plus `extra_env` ("NAME=value").
  explicit ClientProcess(const std::vector<std::string>& args, const std::vector<std::string>& extra_env = {});
  ClientProcess(const ClientProcess&) = delete;
  ClientProcess& operator=(const ClientProcess&) = delete;
  /// Kills the client if it still runs.
  ~ClientProcess();

  /// Reads the client's output until `done(stdout so far)` holds; false after a generous deadline.
  bool wait_for_stdout(const std::function<bool(const std::string&)>& done);
  void send_signal(int signal_number);

  struct Result {
    int exit_status = -1;    ///< -1 when killed by a signal
    int signal = 0;          ///< the signal that ended it, if one did
    bool timed_out = false;  ///< it did not end by the deadline and was killed
    std::string out;
    std::string err;
  };
  /// Waits for the client to end, reading all its output.
  Result finish();

 private:
  /// Reads what is waiting on the pipes within `wait_ms`; false once both are closed.
  bool read_output(int wait_ms);

  pid_t pid_ = -1;
  int out_fd_ = -1;
  int err_fd_ = -1;
  std::string out_;
  std::string err_;
};

/// Runs sdh-teleop to the end.
ClientProcess::Result run_client(const std::vector<std::string>& args, const std::vector<std::string>& extra_env = {});

/// Polls `condition` until it holds; false after a generous deadline.
bool wait_until(const std::function<bool()>& condition);

}  // namespace sdh::client::test
