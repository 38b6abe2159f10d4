// SPDX-License-Identifier: Apache-2.0
#pragma once
// sdh-sim as a child process, for the tests of the live program: its output goes to a file in
// a temporary directory of its own, which the test watches for the lines it waits for; it is
// stopped with SIGINT (or ends by itself after --seconds) and its exit status is read. A child
// still running when the test ends is killed.

#include <sys/types.h>

#include <cstdint>
#include <string>
#include <vector>

namespace sim_test {

/// The monotonic clock the live tests tick their clients on.
double clock_s();

class LiveSim {
 public:
  /// Makes the temporary directory; start() runs the program.
  LiveSim();
  ~LiveSim();
  LiveSim(const LiveSim&) = delete;
  LiveSim& operator=(const LiveSim&) = delete;

  /// Where the test may put the files and sockets it names on the command line.
  const std::string& dir() const { return dir_; }

  /// Runs `program` with `args`, stdout and stderr to one file; false (with a message in
  /// output()) when it cannot be started.
  bool start(const std::string& program, const std::vector<std::string>& args);

  /// The first line of the output that starts with `prefix`, waiting up to `timeout_s` for it;
  /// empty when none came (or the program exited first).
  std::string wait_for_line(const std::string& prefix, double timeout_s);

  /// The two ports from the start-up line of a run with --tcp, or {0, 0} without one.
  struct Ports {
    std::uint16_t sdh2 = 0;
    std::uint16_t tactile = 0;
  };
  Ports wait_for_tcp_ports(double timeout_s);

  /// Sends SIGINT and waits up to `timeout_s` for the exit. The exit status, or -1 when it
  /// did not exit (it is then killed) or died of a signal.
  int stop(double timeout_s);
  /// Waits up to `timeout_s` for it to exit by itself; the same statuses.
  int wait_exit(double timeout_s);

  /// Everything it has printed so far.
  std::string output() const;

 private:
  /// Whether the child is still running; collects its status once it has exited.
  bool running();

  std::string dir_;
  std::string output_path_;
  pid_t pid_ = -1;
  bool exited_ = false;
  int exit_status_ = -1;
};

}  // namespace sim_test
