// SPDX-License-Identifier: Apache-2.0
#include "journal_log.hpp"

#include <sys/stat.h>
#include <sys/uio.h>
#include <systemd/sd-journal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <utility>
#include <vector>

namespace sdh::daemon {

namespace {

std::atomic<std::uint64_t> rejected_fields{0};
std::function<void(const LoggedEntry&)> log_observer;

/// Decided once: the file on stderr does not change under a running daemon.
bool stderr_is_journal() {
  static const bool is_journal = fd_is_journal_stream(std::getenv("JOURNAL_STREAM"), STDERR_FILENO);
  return is_journal;
}

/// Why `key` cannot be one of the extra fields, or null when it can.
const char* field_problem(std::string_view key) {
  if (!is_journal_field_name(key)) {
    return "is not a journal field name (A-Z, 0-9, '_'; not first '_' or a digit; at most 64)";
  }
  if (key == "MESSAGE" || key == "MESSAGE_ID" || key == "PRIORITY" || key == "SYSLOG_IDENTIFIER") {
    return "is set by journal_log itself";
  }
  return nullptr;
}

/// `text` on one line: newlines as "\n"; inside quotes, quotes and backslashes escaped too.
void append_one_line(std::string& out, std::string_view text, bool quoted) {
  for (const char c : text) {
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    if (quoted && (c == '"' || c == '\\')) out += '\\';
    out += c;
  }
}

bool needs_quotes(std::string_view value) {
  return value.empty() || value.find_first_of(" \t\"\\\n") != std::string_view::npos;
}

/// The entry as journal fields; false when journald cannot take it (then it goes to stderr).
bool send_to_journal(LogPriority priority, std::string_view id, std::string_view message,
                     std::span<const LogField> fields) {
  std::vector<std::string> assignments;
  assignments.reserve(4 + fields.size());
  if (!id.empty()) assignments.push_back("MESSAGE_ID=" + std::string(id));
  assignments.push_back("MESSAGE=" + std::string(message));
  assignments.push_back("PRIORITY=" + std::to_string(static_cast<int>(priority)));
  assignments.push_back("SYSLOG_IDENTIFIER=" + std::string(kLogIdentifier));
  for (const LogField& field : fields) {
    assignments.push_back(std::string(field.key) + "=" + std::string(field.value));
  }
  std::vector<iovec> parts;
  parts.reserve(assignments.size());
  for (std::string& assignment : assignments) parts.push_back({assignment.data(), assignment.size()});
  return sd_journal_sendv(parts.data(), static_cast<int>(parts.size())) == 0;
}

/// One write() per line, so that lines of concurrent callers never mix.
void write_stderr(const std::string& line) {
  std::size_t written = 0;
  while (written < line.size()) {
    const ssize_t n = ::write(STDERR_FILENO, line.data() + written, line.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // nowhere left to say it
    written += static_cast<std::size_t>(n);
  }
}

void emit(LogPriority priority, std::string_view id, std::string_view message, std::span<const LogField> fields) {
  if (log_observer) return log_observer(LoggedEntry{priority, id, message, fields});
  if (stderr_is_journal() && send_to_journal(priority, id, message, fields)) return;
  write_stderr(format_log_line(priority, message, fields));
}

}  // namespace

const char* to_string(LogPriority priority) {
  switch (priority) {
    case LogPriority::err: return "error";
    case LogPriority::warning: return "warning";
    case LogPriority::notice: return "notice";
    case LogPriority::info: return "info";
    case LogPriority::debug: return "debug";
  }
  return "?";
}

bool is_journal_field_name(std::string_view key) {
  if (key.empty() || key.size() > 64 || key[0] == '_' || (key[0] >= '0' && key[0] <= '9')) return false;
  for (const char c : key) {
    if (!((c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_')) return false;
  }
  return true;
}

namespace {

/// One entry, its fields checked first; `id` its MESSAGE_ID, or empty for none.
void log_entry(LogPriority priority, std::string_view id, std::string_view message, std::span<const LogField> fields) {
  std::vector<LogField> kept;
  std::vector<std::string> rejections;
  kept.reserve(fields.size());
  for (const LogField& field : fields) {
    if (const char* problem = field_problem(field.key)) {
      rejections.push_back("log field '" + std::string(field.key) + "' " + problem +
                           "; left out of: " + std::string(message));
    } else {
      kept.push_back(field);
    }
  }
  emit(priority, id, message, kept);
  for (const std::string& rejection : rejections) {
    rejected_fields.fetch_add(1, std::memory_order_relaxed);
    emit(sdh::daemon::priority(LogEvent::log_field_rejected), message_id(LogEvent::log_field_rejected), rejection, {});
  }
}

}  // namespace

void journal_log(LogPriority priority, std::string_view message, std::span<const LogField> fields) {
  log_entry(priority, {}, message, fields);
}

void journal_log(LogEvent event, std::string_view message, std::span<const LogField> fields) {
  log_entry(priority(event), message_id(event), message, fields);
}

void set_log_observer(std::function<void(const LoggedEntry&)> observer) { log_observer = std::move(observer); }

bool journal_log_is_structured() { return stderr_is_journal(); }

std::uint64_t rejected_log_fields() { return rejected_fields.load(std::memory_order_relaxed); }

std::string format_log_line(LogPriority priority, std::string_view message, std::span<const LogField> fields) {
  std::string line(kLogIdentifier);
  line += ": ";
  line += to_string(priority);
  line += ": ";
  append_one_line(line, message, false);
  for (std::size_t i = 0; i < fields.size(); ++i) {
    line += i == 0 ? " (" : " ";
    line += fields[i].key;
    line += '=';
    const bool quoted = needs_quotes(fields[i].value);
    if (quoted) line += '"';
    append_one_line(line, fields[i].value, quoted);
    if (quoted) line += '"';
  }
  if (!fields.empty()) line += ')';
  line += '\n';
  return line;
}

bool fd_is_journal_stream(const char* journal_stream, int fd) {
  if (journal_stream == nullptr) return false;
  const std::string_view text(journal_stream);
  const std::size_t colon = text.find(':');
  if (colon == std::string_view::npos) return false;
  std::uint64_t device = 0, inode = 0;
  const auto [device_end, device_error] = std::from_chars(text.data(), text.data() + colon, device);
  const auto [inode_end, inode_error] = std::from_chars(text.data() + colon + 1, text.data() + text.size(), inode);
  if (device_error != std::errc() || device_end != text.data() + colon || inode_error != std::errc() ||
      inode_end != text.data() + text.size()) {
    return false;
  }
  struct stat st {};
  return ::fstat(fd, &st) == 0 && st.st_dev == device && st.st_ino == inode;
}

}  // namespace sdh::daemon
