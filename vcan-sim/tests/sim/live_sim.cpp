// SPDX-License-Identifier: Apache-2.0
#include "live_sim.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

extern char** environ;

namespace sim_test {
namespace {

/// How often the waits look again: short against the deadlines, long against a busy loop.
constexpr auto kLookAgain = std::chrono::milliseconds(10);

}  // namespace

double clock_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

LiveSim::LiveSim() {
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/sdh-sim-live.XXXXXX";
  if (mkdtemp(pattern.data()) != nullptr) dir_ = pattern;
  output_path_ = dir_ + "/sim.out";
}

LiveSim::~LiveSim() {
  if (running()) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  std::error_code ignored;
  if (!dir_.empty()) std::filesystem::remove_all(dir_, ignored);
}

bool LiveSim::start(const std::string& program, const std::vector<std::string>& args) {
  if (dir_.empty()) return false;
  std::vector<std::string> argv_text{program};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, output_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  const int error = posix_spawn(&pid_, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) {
    pid_ = -1;
    std::ofstream(output_path_) << "cannot start " << program << ": " << std::strerror(error) << "\n";
    return false;
  }
  return true;
}

bool LiveSim::running() {
  if (pid_ <= 0 || exited_) return false;
  int status = 0;
  if (waitpid(pid_, &status, WNOHANG) != pid_) return true;
  exited_ = true;
  exit_status_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return false;
}

std::string LiveSim::output() const {
  std::ifstream in(output_path_);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string LiveSim::wait_for_line(const std::string& prefix, double timeout_s) {
  const double end_s = clock_s() + timeout_s;
  for (;;) {
    // Looked at before the output is read, so the lines it printed just before it exited count.
    const bool alive = running();
    std::istringstream lines(output());
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind(prefix, 0) == 0) return line;
    }
    if (!alive || clock_s() > end_s) return "";
    std::this_thread::sleep_for(kLookAgain);
  }
}

LiveSim::Ports LiveSim::wait_for_tcp_ports(double timeout_s) {
  const std::string line = wait_for_line("sdh-sim: ", timeout_s);
  unsigned sdh2 = 0;
  unsigned tactile = 0;
  const std::size_t at = line.find(", sdh2 port ");
  if (at == std::string::npos ||
      std::sscanf(line.c_str() + at, ", sdh2 port %u, tactile port %u", &sdh2, &tactile) != 2 || sdh2 > 65535 ||
      tactile > 65535) {
    return {};
  }
  return {static_cast<std::uint16_t>(sdh2), static_cast<std::uint16_t>(tactile)};
}

int LiveSim::wait_exit(double timeout_s) {
  const double end_s = clock_s() + timeout_s;
  while (running()) {
    if (clock_s() > end_s) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
      exited_ = true;
      return -1;
    }
    std::this_thread::sleep_for(kLookAgain);
  }
  return exit_status_;
}

int LiveSim::stop(double timeout_s) {
  if (running()) kill(pid_, SIGINT);
  return wait_exit(timeout_s);
}

}  // namespace sim_test
