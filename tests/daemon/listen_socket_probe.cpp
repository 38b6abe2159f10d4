// SPDX-License-Identifier: Apache-2.0
// The daemon's command socket set-up on its own, for the socket activation tests
// (test_socket_activation.cpp): takes its listening socket with ListenSocket::open — from
// systemd-socket-activate, or made at PATH — says which, accepts one client, reads one line and
// answers it with the client's credentials: "LINE from pid N, uid U (name), gid G".
//   listen_socket_probe PATH GROUP
// Exit status 0 after answering, 2 when the socket cannot be had (the error on stderr), 3 when
// no client came or it sent no line within 30 s.
#include "listen_socket.hpp"
#include "peer_credentials.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <iostream>
#include <string>

using namespace sdh::daemon;

namespace {

constexpr int kWait_ms = 30'000;

bool wait_readable(int fd) {
  pollfd ready{fd, POLLIN, 0};
  return ::poll(&ready, 1, kWait_ms) > 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: listen_socket_probe PATH GROUP\n";
    return 64;
  }
  ListenSocket::Opened opened = ListenSocket::open(argv[1], argv[2]);
  if (!opened.socket) {
    std::cerr << "listen_socket_probe: " << opened.error << std::endl;
    return 2;
  }
  std::cout << opened.socket->describe() << std::endl;

  if (!wait_readable(opened.socket->fd())) return 3;
  const int client = ::accept4(opened.socket->fd(), nullptr, nullptr, SOCK_CLOEXEC);
  if (client < 0) return 3;
  const PeerCredentialsResult peer = read_peer_credentials(client);
  if (!peer.credentials) {
    std::cerr << "listen_socket_probe: " << peer.error << std::endl;
    return 2;
  }
  std::string line;
  char c = 0;
  while (wait_readable(client) && ::read(client, &c, 1) == 1 && c != '\n') line += c;
  if (c != '\n') return 3;
  const std::string reply = line + " from " + describe(*peer.credentials) + "\n";
  if (::write(client, reply.data(), reply.size()) != static_cast<ssize_t>(reply.size())) return 3;
  ::close(client);
  return 0;
}
