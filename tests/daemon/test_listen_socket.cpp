// SPDX-License-Identifier: Apache-2.0
// The command socket made at a path (no socket activation): a stale file is replaced, a live
// one refused, and the new one is non-blocking, close-on-exec, mode 0660 and in its group.
#include "listen_socket.hpp"

#include "scoped_env.hpp"
#include "temp_dir.hpp"

#include <catch2/catch.hpp>

#include <fcntl.h>
#include <grp.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstring>
#include <fstream>
#include <optional>

using namespace sdh::daemon;
using namespace sdh::test;

namespace {

sockaddr_un address_of(const std::string& path) {
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::memcpy(address.sun_path, path.data(), path.size());
  return address;
}

/// Whether a client can connect to `path` now (the connection is closed again).
bool can_connect(const std::string& path) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  const sockaddr_un address = address_of(path);
  const bool connected = ::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0;
  ::close(fd);
  return connected;
}

std::optional<struct stat> stat_of(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return std::nullopt;
  return st;
}

/// A group other than the process's own that this process may give a file to: any group for
/// root, else one of its supplementary groups.
std::optional<std::pair<std::string, gid_t>> another_usable_group() {
  std::vector<gid_t> candidates;
  if (::geteuid() == 0) {
    for (const char* name : {"nogroup", "daemon", "adm", "users"}) {
      if (const group* g = ::getgrnam(name)) candidates.push_back(g->gr_gid);
    }
  } else {
    std::vector<gid_t> groups(static_cast<std::size_t>(::getgroups(0, nullptr)));
    groups.resize(static_cast<std::size_t>(::getgroups(static_cast<int>(groups.size()), groups.data())));
    candidates = groups;
  }
  for (const gid_t gid : candidates) {
    const group* g = ::getgrgid(gid);
    if (gid != ::getegid() && g) return std::make_pair(std::string(g->gr_name), gid);
  }
  return std::nullopt;
}

/// No systemd sockets for this process: open() must take the path.
void without_socket_activation(ScopedEnv& env) { env.unset("LISTEN_FDS").unset("LISTEN_PID").unset("LISTEN_FDNAMES"); }

}  // namespace

TEST_CASE("a fresh command socket: listening, non-blocking, close-on-exec, mode 0660", "[listen_socket]") {
  TempDir dir;
  ScopedEnv env;
  without_socket_activation(env);
  const std::string path = dir / "command.sock";
  {
    ListenSocket::Opened opened = ListenSocket::open(path, "");
    INFO(opened.error);
    REQUIRE(opened.socket);
    const ListenSocket& socket = *opened.socket;
    CHECK(socket.origin() == ListenSocketOrigin::created_at_path);
    CHECK(socket.path() == path);
    CHECK(socket.describe() == "command socket " + path + ", created (mode 0660, group of the daemon)");
    CHECK((::fcntl(socket.fd(), F_GETFL) & O_NONBLOCK) != 0);
    CHECK((::fcntl(socket.fd(), F_GETFD) & FD_CLOEXEC) != 0);

    const std::optional<struct stat> st = stat_of(path);
    REQUIRE(st);
    CHECK(S_ISSOCK(st->st_mode));
    CHECK((st->st_mode & 07777) == 0660);
    CHECK(st->st_gid == ::getegid());

    REQUIRE(can_connect(path));
    const int client = ::accept4(socket.fd(), nullptr, nullptr, SOCK_CLOEXEC);
    CHECK(client >= 0);
    ::close(client);
  }
  CHECK_FALSE(stat_of(path));  // removed when the socket is closed
}

TEST_CASE("a stale socket file is removed and the path reused", "[listen_socket]") {
  TempDir dir;
  ScopedEnv env;
  without_socket_activation(env);
  const std::string path = dir / "command.sock";
  {  // a daemon that died without cleaning up: the file stays, nobody listens
    const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
    const sockaddr_un address = address_of(path);
    REQUIRE(::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0);
    ::close(fd);
  }
  REQUIRE(stat_of(path));
  REQUIRE_FALSE(can_connect(path));

  ListenSocket::Opened opened = ListenSocket::open(path, "");
  INFO(opened.error);
  REQUIRE(opened.socket);
  CHECK(can_connect(path));
}

TEST_CASE("a socket someone listens on is refused and left working", "[listen_socket]") {
  TempDir dir;
  ScopedEnv env;
  without_socket_activation(env);
  const std::string path = dir / "command.sock";
  ListenSocket::Opened first = ListenSocket::open(path, "");
  REQUIRE(first.socket);
  const std::optional<struct stat> before = stat_of(path);

  const ListenSocket::Opened second = ListenSocket::open(path, "");
  CHECK_FALSE(second.socket);
  CHECK(second.error == "another sdh-teleopd is running on " + path);

  const std::optional<struct stat> after = stat_of(path);
  REQUIRE(after);
  CHECK(after->st_ino == before->st_ino);
  CHECK(can_connect(path));
}

TEST_CASE("a file that is not a socket is left alone", "[listen_socket]") {
  TempDir dir;
  ScopedEnv env;
  without_socket_activation(env);
  const std::string path = dir / "command.sock";
  std::ofstream(path) << "notes\n";
  const ListenSocket::Opened opened = ListenSocket::open(path, "");
  CHECK_FALSE(opened.socket);
  CHECK(opened.error == path + " exists and is not a socket; it is left alone");
  std::ifstream in(path);
  std::string content;
  std::getline(in, content);
  CHECK(content == "notes");
}

TEST_CASE("the socket's group: by name, or an unknown name refused before anything is made", "[listen_socket]") {
  TempDir dir;
  ScopedEnv env;
  without_socket_activation(env);
  const std::string path = dir / "command.sock";

  SECTION("an unknown group") {
    const ListenSocket::Opened opened = ListenSocket::open(path, "no-such-group-sdh");
    CHECK_FALSE(opened.socket);
    CHECK(opened.error ==
          "socket group 'no-such-group-sdh' does not exist (socket.group in the configuration; \"\" "
          "keeps the daemon's own group)");
    CHECK_FALSE(stat_of(path));
  }
  SECTION("a group by name") {
    const auto other = another_usable_group();
    if (!other) {
      WARN("this process may give files to no group but its own; only the default group is checked");
      return;
    }
    ListenSocket::Opened opened = ListenSocket::open(path, other->first);
    INFO(opened.error);
    REQUIRE(opened.socket);
    CHECK(stat_of(path)->st_gid == other->second);
    CHECK(opened.socket->describe() == "command socket " + path + ", created (mode 0660, group " + other->first + ")");
  }
}

TEST_CASE("paths that cannot be bound are errors naming them", "[listen_socket]") {
  TempDir dir;
  ScopedEnv env;
  without_socket_activation(env);

  const std::string missing = dir / "no-such-dir/command.sock";
  const ListenSocket::Opened in_missing_dir = ListenSocket::open(missing, "");
  CHECK_FALSE(in_missing_dir.socket);
  CHECK(in_missing_dir.error ==
        "cannot bind " + missing + ": No such file or directory (its directory does not exist)");

  const ListenSocket::Opened too_long = ListenSocket::open(dir / std::string(120, 'x'), "");
  CHECK_FALSE(too_long.socket);
  CHECK_THAT(too_long.error, Catch::EndsWith("a Unix socket path has at most 107"));

  const ListenSocket::Opened empty = ListenSocket::open("", "");
  CHECK_FALSE(empty.socket);
  CHECK(empty.error == "socket path is empty (socket.path in the configuration)");
}
