// SPDX-License-Identifier: Apache-2.0
#pragma once
// A program run by a test: its environment adjusted, its stdin a pipe the test writes to, its
// stdout and stderr in files, killed if the test ends first. Exits are awaited through a pidfd,
// so waiting is for the event itself, with a deadline.

#include <sys/types.h>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sdh::test {

struct ChildOptions {
  std::vector<std::string> set_env;    ///< "NAME=value"
  std::vector<std::string> unset_env;  ///< names
  /// WATCHDOG_PID set to the child's own pid, as systemd sets it for the main process.
  bool watchdog_pid_is_child = false;
  std::string stdout_path;  ///< empty: the test's own
  std::string stderr_path;
};

class ChildProcess {
 public:
  /// Starts argv[0] (a path) with argv. Throws std::runtime_error when it cannot fork.
  ChildProcess(const std::vector<std::string>& argv, const ChildOptions& options);
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  /// Kills the child (SIGKILL) if it still runs, and reaps it.
  ~ChildProcess();

  pid_t pid() const { return pid_; }
  /// Writes `line` and a newline to the child's stdin.
  void send_line(std::string_view line);
  void close_stdin();
  /// The exit status (128 + N when killed by signal N) once the child has exited; none if it
  /// still runs after `timeout_s`.
  std::optional<int> wait_exit(double timeout_s);

 private:
  pid_t pid_ = -1;
  int pidfd_ = -1;
  int stdin_fd_ = -1;
  std::optional<int> status_;
};

/// The whole content of a file; "" when it cannot be read.
std::string read_file(const std::string& path);

}  // namespace sdh::test
