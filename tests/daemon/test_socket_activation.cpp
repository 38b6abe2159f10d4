// SPDX-License-Identifier: Apache-2.0
// The command socket under systemd's socket activation, with systemd's own launcher
// (systemd-socket-activate -l ...) in front of listen_socket_probe: the socket it passes is
// taken and its client answered with the client's credentials; a socket of the wrong kind,
// two sockets, or a file instead of a socket are start-up errors naming what was passed.
#include "child_process.hpp"
#include "temp_dir.hpp"

#include <catch2/catch.hpp>

#include <netinet/in.h>
#include <poll.h>
#include <pwd.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <thread>

using namespace sdh::test;

namespace {

/// For anything that must happen: generous, so that a loaded machine only makes it slow.
constexpr double kDeadline_s = 20.0;

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

/// Calls `attempt` until it returns a descriptor or the deadline passes (-1): the launcher binds
/// its sockets some time after it has been started.
template <class Attempt>
int retry_until_deadline(Attempt attempt) {
  const double deadline = now_s() + kDeadline_s;
  for (;;) {
    const int fd = attempt();
    if (fd >= 0 || now_s() > deadline) return fd;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));  // the next attempt, not a wait for success
  }
}

int connect_unix(const std::string& path, int type) {
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::memcpy(address.sun_path, path.data(), path.size());
  return retry_until_deadline([&] {
    const int fd = ::socket(AF_UNIX, type | SOCK_CLOEXEC, 0);
    if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0) return fd;
    ::close(fd);
    return -1;
  });
}

int connect_tcp(std::uint16_t port) {
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(port);
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return retry_until_deadline([&] {
    const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0) return fd;
    ::close(fd);
    return -1;
  });
}

/// A loopback port that was free a moment ago.
std::uint16_t free_tcp_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof address;
  ::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address);
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length);
  ::close(fd);
  return ntohs(address.sin_port);
}

/// Sends `line` and a newline, and reads the answer up to its newline.
std::string exchange_line(int fd, const std::string& line) {
  const std::string sent = line + "\n";
  if (::write(fd, sent.data(), sent.size()) != static_cast<ssize_t>(sent.size())) return "(write failed)";
  std::string answer;
  char c = 0;
  pollfd readable{fd, POLLIN, 0};
  while (::poll(&readable, 1, static_cast<int>(kDeadline_s * 1000)) > 0 && ::read(fd, &c, 1) == 1 && c != '\n') {
    answer += c;
  }
  return answer;
}

struct Launch {
  TempDir dir;
  ChildOptions options;

  Launch() {
    options.unset_env = {"LISTEN_FDS", "LISTEN_PID", "LISTEN_FDNAMES", "NOTIFY_SOCKET"};
    options.stdout_path = dir / "probe.out";
    options.stderr_path = dir / "probe.err";
  }
  /// systemd-socket-activate with `listen_arguments`, then the probe.
  std::vector<std::string> under_launcher(const std::vector<std::string>& listen_arguments) {
    std::vector<std::string> argv{SDH_SYSTEMD_SOCKET_ACTIVATE};
    argv.insert(argv.end(), listen_arguments.begin(), listen_arguments.end());
    argv.insert(argv.end(), {SDH_LISTEN_SOCKET_PROBE, dir / "not-made.sock", ""});
    return argv;
  }
  std::string out() const { return read_file(options.stdout_path); }
  /// The probe's last word on stderr, after what the launcher says there itself.
  std::string probe_error() const {
    std::string text = read_file(options.stderr_path);
    if (text.ends_with('\n')) text.pop_back();
    return text.substr(text.rfind('\n') + 1);
  }
};

}  // namespace

TEST_CASE("the socket systemd passes is taken, and its client answered with its credentials", "[socket_activation]") {
  Launch launch;
  const std::string path = launch.dir / "command.sock";
  ChildProcess probe(launch.under_launcher({"-l", path}), launch.options);

  const int client = connect_unix(path, SOCK_STREAM);
  REQUIRE(client >= 0);
  const std::string answer = exchange_line(client, "hello");
  ::close(client);
  const passwd* me = ::getpwuid(::geteuid());
  REQUIRE(me);
  CHECK(answer == "hello from pid " + std::to_string(::getpid()) + ", uid " + std::to_string(::geteuid()) + " (" +
                      me->pw_name + "), gid " + std::to_string(::getegid()));
  CHECK(probe.wait_exit(kDeadline_s) == 0);
  INFO("stderr: " << read_file(launch.options.stderr_path));
  CHECK_THAT(launch.out(), Catch::StartsWith("command socket " + path + ", passed by systemd (socket activation)"));
  struct stat st {};
  CHECK(::stat((launch.dir / "not-made.sock").c_str(), &st) != 0);  // the configured path is not used
}

TEST_CASE("a datagram socket from systemd is refused, naming what it is", "[socket_activation]") {
  Launch launch;
  const std::string path = launch.dir / "command.sock";
  ChildProcess probe(launch.under_launcher({"--datagram", "-l", path}), launch.options);
  const int sender = connect_unix(path, SOCK_DGRAM);  // the launcher starts the probe on the first datagram
  REQUIRE(sender >= 0);
  REQUIRE(::send(sender, "x", 1, 0) == 1);
  CHECK(probe.wait_exit(kDeadline_s) == 2);
  ::close(sender);
  CHECK(launch.probe_error() ==
        "listen_socket_probe: the socket systemd passed (fd 3) must be a listening AF_UNIX "
        "SOCK_STREAM socket, but it is an AF_UNIX SOCK_DGRAM socket on " +
            path);
}

TEST_CASE("a TCP socket from systemd is refused, naming its address", "[socket_activation]") {
  Launch launch;
  const std::uint16_t port = free_tcp_port();
  const std::string address = "127.0.0.1:" + std::to_string(port);
  ChildProcess probe(launch.under_launcher({"-l", address}), launch.options);
  const int client = connect_tcp(port);
  REQUIRE(client >= 0);
  CHECK(probe.wait_exit(kDeadline_s) == 2);
  ::close(client);
  CHECK(launch.probe_error() ==
        "listen_socket_probe: the socket systemd passed (fd 3) must be a listening AF_UNIX "
        "SOCK_STREAM socket, but it is an AF_INET SOCK_STREAM socket listening on " +
            address);
}

TEST_CASE("two sockets from systemd are refused, each named", "[socket_activation]") {
  Launch launch;
  const std::string first = launch.dir / "first.sock", second = launch.dir / "second.sock";
  ChildProcess probe(launch.under_launcher({"-l", first, "-l", second, "--fdname", "command:extra"}), launch.options);
  const int client = connect_unix(first, SOCK_STREAM);
  REQUIRE(client >= 0);
  CHECK(probe.wait_exit(kDeadline_s) == 2);
  ::close(client);
  CHECK(launch.probe_error() ==
        "listen_socket_probe: systemd passed 2 sockets (fd 3 'command' an AF_UNIX SOCK_STREAM socket "
        "listening on " +
            first + "; fd 4 'extra' an AF_UNIX SOCK_STREAM socket listening on " + second +
            "); sdh-teleopd takes exactly one, its command socket (check the ListenStream= "
            "lines of sdh-teleopd.socket)");
}

TEST_CASE("a file passed as the socket is refused", "[socket_activation]") {
  Launch launch;
  const std::string file = launch.dir / "not-a-socket";
  std::ofstream(file) << "x\n";
  // Passed the way systemd passes descriptors: fd 3, LISTEN_FDS=1, LISTEN_PID the receiver's pid
  // (the shell's, which exec keeps).
  launch.options.set_env = {"PASSED_FILE=" + file};
  ChildProcess probe({"/bin/sh", "-c", "LISTEN_FDS=1 LISTEN_PID=$$ exec \"$0\" \"$@\" 3<\"$PASSED_FILE\"",
                      SDH_LISTEN_SOCKET_PROBE, launch.dir / "not-made.sock", ""},
                     launch.options);
  CHECK(probe.wait_exit(kDeadline_s) == 2);
  CHECK(launch.probe_error() ==
        "listen_socket_probe: the socket systemd passed (fd 3) must be a listening AF_UNIX "
        "SOCK_STREAM socket, but it is a regular file, not a socket");
}
