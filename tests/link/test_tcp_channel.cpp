// SPDX-License-Identifier: Apache-2.0
// The byte channel over TCP: non-blocking connect, transfer, loss of the peer and reconnection.
#include "sdh/link/tcp_channel.hpp"

#include "service_until.hpp"

#include <catch2/catch.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <vector>

using namespace sdh::link;

using sdh::test::service_until;

namespace {

/// A listening socket on an ephemeral loopback port: the far end of the channel.
class Listener {
 public:
  Listener() {
    fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    REQUIRE(::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
    REQUIRE(::listen(fd_, 4) == 0);
    socklen_t len = sizeof a;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
  }
  ~Listener() { ::close(fd_); }
  std::uint16_t port() const { return port_; }
  /// Accepts a pending connection, or returns -1 if none is waiting.
  int accept_now() {
    pollfd p{fd_, POLLIN, 0};
    return ::poll(&p, 1, 0) > 0 ? ::accept(fd_, nullptr, nullptr) : -1;
  }

 private:
  int fd_ = -1;
  std::uint16_t port_ = 0;
};

const TcpByteChannel::Timing kFastRetry{.connect_timeout_s = 1.0, .first_retry_s = 0.01, .max_retry_s = 0.05};

}  // namespace

TEST_CASE("connects without blocking and carries bytes both ways", "[tcp]") {
  Listener listener;
  auto opened = TcpByteChannel::resolve("127.0.0.1", listener.port(), kFastRetry);
  REQUIRE(opened.channel);
  TcpByteChannel& channel = *opened.channel;
  CHECK_FALSE(channel.connected());
  int peer = -1;
  REQUIRE(service_until(channel,
                        [&] { return channel.connected() && (peer >= 0 || (peer = listener.accept_now()) >= 0); }));
  CHECK(channel.counters().connects == 1);

  const std::array<std::uint8_t, 3> request{0x84, 0x01, 0x00};  // a binary "state" read
  CHECK(channel.send(request) == 3);
  std::vector<std::uint8_t> at_peer(3);
  REQUIRE(service_until(channel, [&] { return channel.counters().bytes_sent == 3; }));
  REQUIRE(::recv(peer, at_peer.data(), 3, MSG_WAITALL) == 3);
  CHECK(at_peer == std::vector<std::uint8_t>(request.begin(), request.end()));

  const char reply[] = "VER=0.0.3.1\r\n";
  REQUIRE(::send(peer, reply, sizeof reply - 1, 0) == static_cast<ssize_t>(sizeof reply - 1));
  std::vector<std::uint8_t> received;
  REQUIRE(service_until(channel, [&] {
    std::array<std::uint8_t, 5> chunk{};  // read in small pieces: boundaries mean nothing
    for (std::size_t n; (n = channel.receive(chunk)) > 0;)
      received.insert(received.end(), chunk.begin(), chunk.begin() + n);
    return received.size() == sizeof reply - 1;
  }));
  CHECK(std::string(received.begin(), received.end()) == reply);
  ::close(peer);
}

TEST_CASE("a refused connection is retried with backoff, never waited on", "[tcp]") {
  std::uint16_t closed_port = 0;
  {
    Listener gone;
    closed_port = gone.port();
  }
  auto opened = TcpByteChannel::resolve("127.0.0.1", closed_port, kFastRetry);
  REQUIRE(opened.channel);
  TcpByteChannel& channel = *opened.channel;
  REQUIRE(service_until(channel, [&] { return channel.counters().connect_failures >= 3; }));
  CHECK_FALSE(channel.connected());
  CHECK(channel.counters().last_errno == ECONNREFUSED);
  // While disconnected nothing is accepted for sending.
  const std::array<std::uint8_t, 1> byte{0x20};
  CHECK(channel.send(byte) == 0);
}

TEST_CASE("when the far end closes, the channel reconnects", "[tcp]") {
  Listener listener;
  auto opened = TcpByteChannel::resolve("127.0.0.1", listener.port(), kFastRetry);
  REQUIRE(opened.channel);
  TcpByteChannel& channel = *opened.channel;
  int peer = -1;
  REQUIRE(service_until(channel,
                        [&] { return channel.connected() && (peer >= 0 || (peer = listener.accept_now()) >= 0); }));
  ::close(peer);
  REQUIRE(service_until(channel, [&] { return channel.counters().disconnects == 1; }));
  peer = -1;
  REQUIRE(service_until(channel,
                        [&] { return channel.connected() && (peer >= 0 || (peer = listener.accept_now()) >= 0); }));
  CHECK(channel.counters().connects == 2);
  ::close(peer);
}

TEST_CASE("an unresolvable host is reported at start-up, by name", "[tcp]") {
  auto opened = TcpByteChannel::resolve("no-such-host.invalid", 23, TcpByteChannel::Timing{});
  CHECK_FALSE(opened.channel);
  CHECK(opened.error.find("no-such-host.invalid:23") != std::string::npos);
}
