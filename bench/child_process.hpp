// SPDX-License-Identifier: Apache-2.0
#pragma once
// A child process whose standard output and error go to memory files, read once it has ended:
// the child never blocks on a full pipe while the parent is busy measuring, and the parent
// never reads while it measures.

#include <sys/types.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sdh::bench {

struct ChildExit {
  bool exited = false;  ///< ended by itself; `status` is its exit status
  int status = 0;
  int signal = 0;          ///< the signal that ended it, when !exited
  bool timed_out = false;  ///< still running at the deadline, so it was killed
  /// "exit status 0", "killed by signal 9 (still running at the deadline)", ...
  std::string describe() const;
};

class CapturedChild {
 public:
  struct Started;

  /// Starts argv[0], looked up on PATH, with stdin from /dev/null and SIGINT and SIGTERM at
  /// their defaults. It inherits the caller's scheduling and CPU affinity, so start it before
  /// the caller changes its own.
  static Started start(const std::vector<std::string>& argv);

  CapturedChild(CapturedChild&& other) noexcept;
  CapturedChild& operator=(CapturedChild&&) = delete;
  CapturedChild(const CapturedChild&) = delete;
  /// A child still running is killed and reaped.
  ~CapturedChild();

  pid_t pid() const { return pid_; }
  /// Waits until the child has ended or `timeout_ms` passed (0: just looks); true once it ended.
  bool wait_for_exit(int timeout_ms);
  /// Sends `signal` to the child, if it is still running.
  void send(int signal) const;
  /// Waits for the end until `timeout_ms`, then kills the child (SIGKILL) and reaps it.
  ChildExit finish(int timeout_ms);

  std::string captured_stdout() const;
  std::string captured_stderr() const;

 private:
  CapturedChild(pid_t pid, int pidfd, int out_fd, int err_fd)
      : pid_(pid), pidfd_(pidfd), out_fd_(out_fd), err_fd_(err_fd) {}
  void reap(bool timed_out);

  pid_t pid_ = -1;
  int pidfd_ = -1;  ///< readable once the child has ended
  int out_fd_ = -1;
  int err_fd_ = -1;
  std::optional<ChildExit> exit_;
};

struct CapturedChild::Started {
  std::optional<CapturedChild> child;
  std::string error;  ///< why it could not be started, with the system's reason
};

}  // namespace sdh::bench
