// SPDX-License-Identifier: Apache-2.0
// journal_log: the stderr line, the journal field names, and the JOURNAL_STREAM check that
// decides between the two. Entries reaching a real journald are checked by journal-on-journald.
#include "journal_log.hpp"

#include "scoped_env.hpp"
#include "temp_dir.hpp"

#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <vector>

using namespace sdh::daemon;
using namespace sdh::test;

namespace {

std::string line_of(LogPriority priority, std::string_view message, std::initializer_list<LogField> fields) {
  return format_log_line(priority, message, std::span<const LogField>(fields.begin(), fields.size()));
}

std::string stream_id(const struct stat& st) { return std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino); }

/// Runs `body` with this process's stderr going to a file, and returns what was written there.
template <class Body>
std::string captured_stderr(const TempDir& dir, Body body) {
  const std::string path = dir / "stderr";
  const int file = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  const int saved = ::dup(STDERR_FILENO);
  ::dup2(file, STDERR_FILENO);
  body();
  ::dup2(saved, STDERR_FILENO);
  ::close(saved);
  ::close(file);
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

TEST_CASE("the stderr line: identifier, priority, message, fields", "[journal_log]") {
  CHECK(line_of(LogPriority::warning, "tactile link down", {{"FAULT", "tactile_stale"}, {"CODE", "2"}}) ==
        "sdh-teleopd: warning: tactile link down (FAULT=tactile_stale CODE=2)\n");
  CHECK(line_of(LogPriority::info, "started", {}) == "sdh-teleopd: info: started\n");
  CHECK(line_of(LogPriority::err, "x", {}) == "sdh-teleopd: error: x\n");
  CHECK(line_of(LogPriority::notice, "x", {}) == "sdh-teleopd: notice: x\n");
  CHECK(line_of(LogPriority::debug, "x", {}) == "sdh-teleopd: debug: x\n");
}

TEST_CASE("the stderr line stays one line, and values with blanks are quoted", "[journal_log]") {
  CHECK(
      line_of(LogPriority::err, "two\nlines", {{"PEER_USER", "ann marie"}, {"NOTE", "say \"hi\"\n"}, {"EMPTY", ""}}) ==
      "sdh-teleopd: error: two\\nlines (PEER_USER=\"ann marie\" NOTE=\"say \\\"hi\\\"\\n\" EMPTY=\"\")\n");
}

TEST_CASE("journal field names", "[journal_log]") {
  for (const char* good : {"CODE", "FAULT", "PEER_UID", "A", "X9_Y"}) {
    INFO(good);
    CHECK(is_journal_field_name(good));
  }
  for (const char* bad : {"", "code", "_PID", "9LIVES", "PEER-UID", "A B", "CODÉ"}) {
    INFO(bad);
    CHECK_FALSE(is_journal_field_name(bad));
  }
  CHECK(is_journal_field_name(std::string(64, 'A')));
  CHECK_FALSE(is_journal_field_name(std::string(65, 'A')));
}

TEST_CASE("JOURNAL_STREAM names the journal only when it is the file on that descriptor", "[journal_log]") {
  TempDir dir;
  const std::string path = dir / "log";
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0600);
  REQUIRE(fd >= 0);
  struct stat st {};
  REQUIRE(::fstat(fd, &st) == 0);
  CHECK(fd_is_journal_stream(stream_id(st).c_str(), fd));

  const std::string other_inode = std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino + 1);
  CHECK_FALSE(fd_is_journal_stream(other_inode.c_str(), fd));
  for (const char* malformed : {"", "12", ":", "a:b", "1:2:3", " 1:2"}) {
    INFO(malformed);
    CHECK_FALSE(fd_is_journal_stream(malformed, fd));
  }
  CHECK_FALSE(fd_is_journal_stream(nullptr, fd));
  ::close(fd);
}

TEST_CASE("away from the journal an entry is one line on stderr, and a bad field is left out and named",
          "[journal_log]") {
  TempDir dir;
  ScopedEnv env;
  env.unset("JOURNAL_STREAM");
  const std::uint64_t rejected_before = rejected_log_fields();
  const std::string written = captured_stderr(dir, [] {
    journal_log(LogPriority::warning, "peer connected", {{"PEER_UID", "1000"}, {"peer-pid", "77"}, {"PRIORITY", "0"}});
  });
  CHECK(written ==
        "sdh-teleopd: warning: peer connected (PEER_UID=1000)\n"
        "sdh-teleopd: error: log field 'peer-pid' is not a journal field name (A-Z, 0-9, '_'; not first '_' or "
        "a "
        "digit; at most 64); left out of: peer connected\n"
        "sdh-teleopd: error: log field 'PRIORITY' is set by journal_log itself; left out of: peer connected\n");
  CHECK(rejected_log_fields() - rejected_before == 2);
}
