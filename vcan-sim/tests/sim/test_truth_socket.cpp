// SPDX-License-Identifier: Apache-2.0
// The truth socket: every reader gets every line whole, a reader that does not read loses whole
// lines without holding up the others, readers that go are noticed, and the socket file is
// claimed and released with care.
#include "sdh/sim/truth_socket.hpp"

#include <catch2/catch.hpp>

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

using namespace sdh::sim;

namespace {

/// A fresh temporary directory, removed with everything in it at the end of the test.
struct TempDir {
  std::string path;
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "truth-socket.XXXXXX").string();
    REQUIRE(mkdtemp(pattern.data()) != nullptr);
    path = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
};

sockaddr_un address_of(const std::string& path) {
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::memcpy(address.sun_path, path.c_str(), path.size() + 1);
  return address;
}

/// A reader's end, non-blocking.
struct Client {
  int fd = -1;
  explicit Client(const std::string& path) {
    fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    const sockaddr_un address = address_of(path);
    REQUIRE(::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0);
  }
  ~Client() { close(); }
  void close() {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }
  /// Everything that has arrived.
  std::string read_all() {
    std::string out;
    char buf[65536];
    for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;) out.append(buf, static_cast<std::size_t>(n));
    return out;
  }
};

TruthSocket listen_at(const std::string& path) {
  TruthSocket::Opened opened = TruthSocket::open(path);
  INFO(opened.error);
  REQUIRE(opened.socket);
  return std::move(*opened.socket);
}

/// Services until `n` readers are connected (a connect is complete before accept, so one
/// service suffices; the loop only guards against a spurious early return).
void accept_readers(TruthSocket& socket, std::size_t n) {
  for (int i = 0; i < 100 && socket.readers() < n; ++i) socket.wait_and_service(10);
  REQUIRE(socket.readers() == n);
}

std::string numbered_line(int i) {
  // About as long as a real truth line, so the socket buffers fill after as many lines.
  return "{\"n\":" + std::to_string(i) + ",\"pad\":\"" + std::string(600, 'x') + "\"}\n";
}

/// The numbers of the lines in `text`; fails on a line that is not one numbered_line() whole.
std::vector<int> numbers_in(const std::string& text) {
  std::vector<int> numbers;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    const int n = std::atoi(line.c_str() + 5);
    REQUIRE(line + "\n" == numbered_line(n));
    numbers.push_back(n);
  }
  REQUIRE((text.empty() || text.back() == '\n'));
  return numbers;
}

}  // namespace

TEST_CASE("The truth socket sends every line whole and in order to every reader") {
  TempDir dir;
  TruthSocket socket = listen_at(dir.path + "/truth.sock");
  Client a(socket.path());
  Client b(socket.path());
  accept_readers(socket, 2);
  std::string got_a;
  std::string got_b;
  for (int i = 0; i < 100; ++i) {
    socket.broadcast(numbered_line(i));
    got_a += a.read_all();
    got_b += b.read_all();
  }
  const std::vector<int> numbers = numbers_in(got_a);
  REQUIRE(numbers.size() == 100);
  for (int i = 0; i < 100; ++i) CHECK(numbers[i] == i);
  CHECK(got_b == got_a);
  CHECK(socket.counters().lines_sent == 200);
  CHECK(socket.counters().lines_dropped == 0);
}

TEST_CASE("A truth reader that does not read loses whole lines and holds up nobody") {
  TempDir dir;
  TruthSocket socket = listen_at(dir.path + "/truth.sock");
  Client reading(socket.path());
  Client stuck(socket.path());
  accept_readers(socket, 2);
  // Far more than a socket buffer holds (about 200 kB by default, some 300 such lines).
  constexpr int kLines = 5000;
  std::string got;
  for (int i = 0; i < kLines; ++i) {
    socket.broadcast(numbered_line(i));
    got += reading.read_all();
  }
  const std::vector<int> numbers = numbers_in(got);
  REQUIRE(numbers.size() == kLines);
  CHECK(numbers.back() == kLines - 1);
  CHECK(socket.counters().lines_dropped > 0);

  // What the stuck reader finally reads: the first lines, in order. Its buffer emptied, the rest
  // of a line the socket took in part goes first, then new lines whole.
  std::string stuck_text = stuck.read_all();
  socket.broadcast(numbered_line(kLines));
  stuck_text += stuck.read_all();
  const std::vector<int> stuck_numbers = numbers_in(stuck_text);
  REQUIRE_FALSE(stuck_numbers.empty());
  CHECK(stuck_numbers.front() == 0);
  CHECK(stuck_numbers.back() == kLines);
  CHECK(std::is_sorted(stuck_numbers.begin(), stuck_numbers.end()));
  CHECK(stuck_numbers.size() < static_cast<std::size_t>(kLines));
  CHECK(socket.counters().lines_dropped + stuck_numbers.size() == static_cast<std::size_t>(kLines + 1));
}

TEST_CASE("A truth reader that hangs up is noticed and the others go on") {
  TempDir dir;
  TruthSocket socket = listen_at(dir.path + "/truth.sock");
  Client staying(socket.path());
  Client leaving(socket.path());
  accept_readers(socket, 2);
  leaving.close();
  for (int i = 0; i < 100 && socket.readers() > 1; ++i) socket.wait_and_service(10);
  CHECK(socket.readers() == 1);
  CHECK(socket.counters().readers_gone == 1);
  socket.broadcast(numbered_line(7));
  CHECK(numbers_in(staying.read_all()) == std::vector<int>{7});
}

TEST_CASE("The truth socket refuses readers beyond its maximum") {
  TempDir dir;
  TruthSocket socket = listen_at(dir.path + "/truth.sock");
  std::vector<std::unique_ptr<Client>> clients;
  // One at a time, each accepted (or refused) before the next: the listen backlog is short.
  for (std::size_t i = 0; i < TruthSocket::kMaxReaders + 2; ++i) {
    clients.push_back(std::make_unique<Client>(socket.path()));
    socket.wait_and_service(0);
  }
  CHECK(socket.readers() == TruthSocket::kMaxReaders);
  CHECK(socket.counters().readers_refused == 2);
}

TEST_CASE("The truth socket file: a stale one is replaced, anything else refused, removed at the end") {
  TempDir dir;
  const std::string path = dir.path + "/truth.sock";
  SECTION("left over by a process that has gone") {
    const int stale = ::socket(AF_UNIX, SOCK_STREAM, 0);
    const sockaddr_un address = address_of(path);
    REQUIRE(::bind(stale, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0);
    ::close(stale);  // bound, never listened: connecting is refused, as after a crash
    {
      TruthSocket socket = listen_at(path);
      Client reader(path);
      accept_readers(socket, 1);
    }
    CHECK_FALSE(std::filesystem::exists(path));
  }
  SECTION("in use by another listener") {
    TruthSocket first = listen_at(path);
    const TruthSocket::Opened second = TruthSocket::open(path);
    CHECK_FALSE(second.socket);
    CHECK(second.error == "truth socket " + path + " is in use by another process");
    CHECK(std::filesystem::exists(path));  // the first one's, untouched
  }
  SECTION("a regular file") {
    std::ofstream(path) << "keep me\n";
    const TruthSocket::Opened opened = TruthSocket::open(path);
    CHECK_FALSE(opened.socket);
    CHECK(opened.error == "truth socket " + path + " exists and is not a socket");
    std::ifstream kept(path);
    std::string text;
    std::getline(kept, text);
    CHECK(text == "keep me");
  }
  SECTION("in a directory that does not exist") {
    const TruthSocket::Opened opened = TruthSocket::open(dir.path + "/none/truth.sock");
    CHECK_FALSE(opened.socket);
    CHECK(opened.error.find(dir.path + "/none/truth.sock") != std::string::npos);
    CHECK(opened.error.find("No such file or directory") != std::string::npos);
  }
  SECTION("too long for a Unix socket address") {
    const TruthSocket::Opened opened = TruthSocket::open(dir.path + "/" + std::string(120, 's'));
    CHECK_FALSE(opened.socket);
    CHECK(opened.error.find("longer than 107 bytes") != std::string::npos);
  }
}
