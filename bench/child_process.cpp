// SPDX-License-Identifier: Apache-2.0
#include "child_process.hpp"

#include "sdh/rt/periodic_loop.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

extern char** environ;

namespace sdh::bench {

namespace {

std::string read_all(int fd) {
  std::string text;
  char buffer[4096];
  for (off_t offset = 0;;) {
    const ssize_t n = ::pread(fd, buffer, sizeof buffer, offset);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return text;
    text.append(buffer, static_cast<std::size_t>(n));
    offset += n;
  }
}

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

}  // namespace

std::string ChildExit::describe() const {
  if (exited) return "exit status " + std::to_string(status);
  std::string text = "killed by signal " + std::to_string(signal) + " (" + ::strsignal(signal) + ")";
  if (timed_out) text += ", still running at the deadline";
  return text;
}

CapturedChild::Started CapturedChild::start(const std::vector<std::string>& argv) {
  const auto failed = [&](const char* what, int error) {
    return Started{std::nullopt, "cannot start " + argv.at(0) + ": " + what + ": " + std::strerror(error)};
  };
  int out_fd = ::memfd_create("child-stdout", MFD_CLOEXEC);
  int err_fd = ::memfd_create("child-stderr", MFD_CLOEXEC);
  if (out_fd < 0 || err_fd < 0) {
    const int error = errno;
    close_fd(out_fd);
    close_fd(err_fd);
    return failed("memfd_create", error);
  }

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, out_fd, 1);
  posix_spawn_file_actions_adddup2(&actions, err_fd, 2);
  // Default dispositions and no blocked signals, so that SIGINT and SIGTERM end the child even
  // when this process was started with them ignored (a background job of a script).
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  sigset_t signals;
  sigemptyset(&signals);
  posix_spawnattr_setsigmask(&attributes, &signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  posix_spawnattr_setsigdefault(&attributes, &signals);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  std::vector<char*> args;
  for (const std::string& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int error = ::posix_spawnp(&pid, args[0], &actions, &attributes, args.data(), environ);
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) {
    close_fd(out_fd);
    close_fd(err_fd);
    return failed("posix_spawnp", error);
  }
  // Through syscall(): glibc 2.36's <sys/pidfd.h> declares pidfd_open without C linkage.
  const int pidfd = static_cast<int>(::syscall(SYS_pidfd_open, pid, 0));
  if (pidfd < 0) {
    const int open_error = errno;
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    close_fd(out_fd);
    close_fd(err_fd);
    return failed("pidfd_open", open_error);
  }
  return Started{CapturedChild(pid, pidfd, out_fd, err_fd), ""};
}

CapturedChild::CapturedChild(CapturedChild&& other) noexcept
    : pid_(other.pid_), pidfd_(other.pidfd_), out_fd_(other.out_fd_), err_fd_(other.err_fd_), exit_(other.exit_) {
  other.pid_ = -1;
  other.pidfd_ = other.out_fd_ = other.err_fd_ = -1;
}

CapturedChild::~CapturedChild() {
  if (pid_ > 0 && !exit_) {
    ::kill(pid_, SIGKILL);
    reap(true);
  }
  close_fd(pidfd_);
  close_fd(out_fd_);
  close_fd(err_fd_);
}

bool CapturedChild::wait_for_exit(int timeout_ms) {
  if (exit_) return true;
  const std::int64_t deadline_ns = rt::monotonic_ns() + std::int64_t{timeout_ms} * 1'000'000;
  for (;;) {
    const std::int64_t left_ms = std::max<std::int64_t>(0, (deadline_ns - rt::monotonic_ns()) / 1'000'000);
    pollfd ended{pidfd_, POLLIN, 0};
    const int ready = ::poll(&ended, 1, static_cast<int>(left_ms));
    if (ready > 0) {
      reap(false);
      return true;
    }
    if (ready == 0 || errno != EINTR) return false;
  }
}

void CapturedChild::send(int signal) const {
  if (pid_ > 0 && !exit_) ::kill(pid_, signal);
}

ChildExit CapturedChild::finish(int timeout_ms) {
  if (!wait_for_exit(timeout_ms)) {
    ::kill(pid_, SIGKILL);
    reap(true);
  }
  return *exit_;
}

void CapturedChild::reap(bool timed_out) {
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  ChildExit e;
  e.exited = WIFEXITED(status);
  e.status = e.exited ? WEXITSTATUS(status) : 0;
  e.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  e.timed_out = timed_out;
  exit_ = e;
}

std::string CapturedChild::captured_stdout() const { return read_all(out_fd_); }
std::string CapturedChild::captured_stderr() const { return read_all(err_fd_); }

}  // namespace sdh::bench
