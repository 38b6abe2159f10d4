// SPDX-License-Identifier: Apache-2.0
#include "client_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace sdh::client::test {

namespace {

using Clock = std::chrono::steady_clock;
/// Far longer than a run of the client takes; a hung client fails its test instead of CTest's.
constexpr std::chrono::seconds kDeadline{15};

}  // namespace

ClientProcess::ClientProcess(const std::vector<std::string>& args, const std::vector<std::string>& extra_env) {
  int out_pipe[2];
  int err_pipe[2];
  if (::pipe2(out_pipe, O_CLOEXEC) != 0 || ::pipe2(err_pipe, O_CLOEXEC) != 0) {
    throw std::runtime_error("pipe2 failed");
  }

  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e) {
    if (std::strncmp(*e, "SDH_TELEOP_SOCKET=", 18) != 0) env.emplace_back(*e);
  }
  env.insert(env.end(), extra_env.begin(), extra_env.end());
  std::vector<std::string> argv_strings{SDH_TELEOP_BINARY};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  const auto pointers = [](std::vector<std::string>& strings) {
    std::vector<char*> p;
    for (std::string& s : strings) p.push_back(s.data());
    p.push_back(nullptr);
    return p;
  };
  std::vector<char*> argv = pointers(argv_strings);
  std::vector<char*> envp = pointers(env);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, err_pipe[1], STDERR_FILENO);
  const int spawned = ::posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  out_fd_ = out_pipe[0];
  err_fd_ = err_pipe[0];
  if (spawned != 0) {
    throw std::runtime_error(std::string("cannot start sdh-teleop: ") + std::strerror(spawned));
  }
}

ClientProcess::~ClientProcess() {
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
  if (out_fd_ >= 0) ::close(out_fd_);
  if (err_fd_ >= 0) ::close(err_fd_);
}

bool ClientProcess::read_output(int wait_ms) {
  pollfd fds[2] = {{out_fd_, POLLIN, 0}, {err_fd_, POLLIN, 0}};
  if (out_fd_ < 0 && err_fd_ < 0) return false;
  ::poll(fds, 2, wait_ms);
  int* fd_of[2] = {&out_fd_, &err_fd_};
  std::string* text_of[2] = {&out_, &err_};
  for (int i = 0; i < 2; ++i) {
    if (*fd_of[i] < 0 || (fds[i].revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
    char chunk[4096];
    const ssize_t n = ::read(*fd_of[i], chunk, sizeof chunk);
    if (n > 0) {
      text_of[i]->append(chunk, static_cast<std::size_t>(n));
    } else {
      ::close(*fd_of[i]);
      *fd_of[i] = -1;
    }
  }
  return out_fd_ >= 0 || err_fd_ >= 0;
}

bool ClientProcess::wait_for_stdout(const std::function<bool(const std::string&)>& done) {
  const auto deadline = Clock::now() + kDeadline;
  while (!done(out_)) {
    if (Clock::now() >= deadline || !read_output(50)) return done(out_);
  }
  return true;
}

void ClientProcess::send_signal(int signal_number) { ::kill(pid_, signal_number); }

ClientProcess::Result ClientProcess::finish() {
  Result result;
  const auto deadline = Clock::now() + kDeadline;
  while (read_output(50)) {
    if (Clock::now() >= deadline) {
      ::kill(pid_, SIGKILL);
      result.timed_out = true;
      break;
    }
  }
  int status = 0;
  ::waitpid(pid_, &status, 0);
  pid_ = -1;
  if (WIFEXITED(status)) result.exit_status = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  result.out = out_;
  result.err = err_;
  return result;
}

ClientProcess::Result run_client(const std::vector<std::string>& args, const std::vector<std::string>& extra_env) {
  return ClientProcess(args, extra_env).finish();
}

bool wait_until(const std::function<bool()>& condition) {
  const auto deadline = Clock::now() + kDeadline;
  while (!condition()) {
    if (Clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace sdh::client::test
