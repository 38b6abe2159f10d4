// SPDX-License-Identifier: Apache-2.0
#include "child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace sdh::test {

namespace {

void redirect(int target_fd, const std::string& path) {
  if (path.empty()) return;
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  if (fd < 0 || ::dup2(fd, target_fd) < 0) ::_exit(126);
  ::close(fd);
}

}  // namespace

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const ChildOptions& options) {
  std::vector<char*> args;
  for (const std::string& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
  args.push_back(nullptr);
  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe for the child's stdin");

  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error("cannot fork for " + argv.at(0));
  if (pid_ == 0) {
    // The test process is single-threaded, so the child may use the environment functions.
    ::dup2(pipe_fds[0], STDIN_FILENO);
    redirect(STDOUT_FILENO, options.stdout_path);
    redirect(STDERR_FILENO, options.stderr_path);
    for (const std::string& name : options.unset_env) ::unsetenv(name.c_str());
    for (const std::string& assignment : options.set_env) ::putenv(const_cast<char*>(assignment.c_str()));
    if (options.watchdog_pid_is_child) ::setenv("WATCHDOG_PID", std::to_string(::getpid()).c_str(), 1);
    ::execv(args[0], args.data());
    std::fprintf(stderr, "cannot run %s\n", args[0]);
    ::_exit(127);
  }
  ::close(pipe_fds[0]);
  stdin_fd_ = pipe_fds[1];
  // Through syscall(): Debian 12's <sys/pidfd.h> declares pidfd_open without C linkage.
  pidfd_ = static_cast<int>(::syscall(SYS_pidfd_open, pid_, 0));
  if (pidfd_ < 0) throw std::runtime_error("pidfd_open for " + argv.at(0));
}

ChildProcess::~ChildProcess() {
  close_stdin();
  if (!status_) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
  ::close(pidfd_);
}

void ChildProcess::send_line(std::string_view line) {
  const std::string text = std::string(line) + "\n";
  // A child that has gone away makes this fail with EPIPE; the test sees that in its exit status.
  struct sigaction ignore {};
  struct sigaction previous {};
  ignore.sa_handler = SIG_IGN;
  ::sigaction(SIGPIPE, &ignore, &previous);
  [[maybe_unused]] const ssize_t n = ::write(stdin_fd_, text.data(), text.size());
  ::sigaction(SIGPIPE, &previous, nullptr);
}

void ChildProcess::close_stdin() {
  if (stdin_fd_ >= 0) ::close(stdin_fd_);
  stdin_fd_ = -1;
}

std::optional<int> ChildProcess::wait_exit(double timeout_s) {
  if (status_) return status_;
  pollfd exited{pidfd_, POLLIN, 0};
  int r = 0;
  do {
    r = ::poll(&exited, 1, static_cast<int>(std::ceil(timeout_s * 1000.0)));
  } while (r < 0 && errno == EINTR);
  if (r <= 0) return std::nullopt;
  int status = 0;
  if (::waitpid(pid_, &status, 0) != pid_) return std::nullopt;
  status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return status_;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace sdh::test
