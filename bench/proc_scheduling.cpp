// SPDX-License-Identifier: Apache-2.0
#include "proc_scheduling.hpp"

#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace sdh::bench {

namespace {

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

bool parse_int(std::string_view text, long long& out) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc{} && end == text.data() + text.size();
}

/// The leading number of a status value such as "68168 kB".
long long leading_kb(std::string_view value) {
  long long kb = 0;
  std::from_chars(value.data(), value.data() + value.size(), kb);
  return kb;
}

}  // namespace

std::optional<ThreadScheduling> parse_thread_stat(std::string_view stat) {
  const std::size_t open = stat.find(" (");
  const std::size_t close = stat.rfind(')');
  if (open == std::string_view::npos || close == std::string_view::npos || close < open) return std::nullopt;
  long long tid = 0;
  if (!parse_int(stat.substr(0, open), tid)) return std::nullopt;
  // After ") " come fields 3 (state) onwards, one blank between each.
  std::string_view rest = stat.substr(close + 1);
  long long rt_priority = -1;
  long long policy = -1;
  for (int field = 2; !rest.empty() && field < 41;) {
    rest.remove_prefix(1);  // the blank before the next field
    const std::size_t end = std::min(rest.find(' '), rest.size());
    ++field;
    const std::string_view value = rest.substr(0, end);
    if (field == 40 && !parse_int(value, rt_priority)) return std::nullopt;
    if (field == 41 && !parse_int(value, policy)) return std::nullopt;
    rest.remove_prefix(end);
  }
  if (policy < 0 || rt_priority < 0) return std::nullopt;
  return ThreadScheduling{static_cast<pid_t>(tid), static_cast<int>(policy), static_cast<int>(rt_priority), ""};
}

std::string status_field(std::string_view status, std::string_view name) {
  for (std::size_t pos = 0; pos < status.size();) {
    const std::size_t end = std::min(status.find('\n', pos), status.size());
    const std::string_view line = status.substr(pos, end - pos);
    pos = end + 1;
    if (line.size() > name.size() && line.starts_with(name) && line[name.size()] == ':') {
      const std::string_view value = line.substr(name.size() + 1);
      const std::size_t first = value.find_first_not_of(" \t");
      return first == std::string_view::npos ? "" : std::string(value.substr(first));
    }
  }
  return "";
}

bool memory_locked(std::string_view status) {
  const long long locked_kb = leading_kb(status_field(status, "VmLck"));
  const long long size_kb = leading_kb(status_field(status, "VmSize"));
  return size_kb > 0 && 2 * locked_kb >= size_kb;
}

std::vector<ThreadScheduling> read_threads(pid_t pid) {
  std::vector<ThreadScheduling> threads;
  std::error_code error;
  const std::filesystem::path tasks = "/proc/" + std::to_string(pid) + "/task";
  for (const auto& entry : std::filesystem::directory_iterator(tasks, error)) {
    std::optional<ThreadScheduling> thread = parse_thread_stat(read_file(entry.path() / "stat"));
    if (!thread) continue;  // the thread ended between listing and reading
    thread->cpus = status_field(read_file(entry.path() / "status"), "Cpus_allowed_list");
    threads.push_back(*thread);
  }
  return threads;
}

ThreadSettings settings_of(const ThreadScheduling& thread, std::string_view process_status) {
  const bool fifo = thread.policy == SCHED_FIFO;
  return ThreadSettings{fifo, fifo ? thread.rt_priority : 0, memory_locked(process_status), thread.cpus};
}

std::optional<ThreadSettings> calling_thread_settings() {
  const pid_t self = ::gettid();
  for (const ThreadScheduling& thread : read_threads(::getpid())) {
    if (thread.tid == self) return settings_of(thread, read_status(::getpid()));
  }
  return std::nullopt;
}

std::string read_status(pid_t pid) { return read_file("/proc/" + std::to_string(pid) + "/status"); }

}  // namespace sdh::bench
