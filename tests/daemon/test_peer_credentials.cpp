// SPDX-License-Identifier: Apache-2.0
// SO_PEERCRED: who is on the other end of a Unix socket, with the user's name.
#include "peer_credentials.hpp"

#include <catch2/catch.hpp>

#include <pwd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <vector>

using namespace sdh::daemon;

TEST_CASE("a socketpair's peer is this process, with its user's name", "[peer_credentials]") {
  int ends[2];
  REQUIRE(::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, ends) == 0);
  const PeerCredentialsResult r = read_peer_credentials(ends[0]);
  ::close(ends[0]);
  ::close(ends[1]);
  INFO(r.error);
  REQUIRE(r.credentials);
  const PeerCredentials& peer = *r.credentials;
  CHECK(peer.pid == ::getpid());
  CHECK(peer.uid == ::geteuid());
  CHECK(peer.gid == ::getegid());
  const passwd* me = ::getpwuid(::geteuid());
  REQUIRE(me);
  CHECK(peer.user == me->pw_name);
  CHECK(describe(peer) == "pid " + std::to_string(::getpid()) + ", uid " + std::to_string(::geteuid()) + " (" +
                              me->pw_name + "), gid " + std::to_string(::getegid()));
}

TEST_CASE("a peer's groups are its primary and supplementary groups when it connected", "[peer_credentials]") {
  int ends[2];
  REQUIRE(::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, ends) == 0);
  const PeerCredentialsResult r = read_peer_credentials(ends[0]);
  ::close(ends[0]);
  ::close(ends[1]);
  REQUIRE(r.credentials);
  std::vector<gid_t> mine(static_cast<std::size_t>(::getgroups(0, nullptr)));
  REQUIRE(::getgroups(static_cast<int>(mine.size()), mine.data()) == static_cast<int>(mine.size()));
  for (const gid_t g : mine) CHECK(in_group(*r.credentials, g));
  CHECK(in_group(*r.credentials, ::getegid()));
  const PeerCredentials stranger{1, 4242, 4343, "", {20, 27}};
  CHECK(in_group(stranger, 4343));
  CHECK(in_group(stranger, 27));
  CHECK_FALSE(in_group(stranger, 0));
}

TEST_CASE("a uid without a name is described by its number", "[peer_credentials]") {
  const PeerCredentials peer{1234, 4242, 4343, "", {}};
  CHECK(describe(peer) == "pid 1234, uid 4242 (no user name), gid 4343");
}

TEST_CASE("a descriptor that is not a socket is an error naming it", "[peer_credentials]") {
  int pipe_fds[2];
  REQUIRE(::pipe(pipe_fds) == 0);
  const PeerCredentialsResult r = read_peer_credentials(pipe_fds[0]);
  ::close(pipe_fds[0]);
  ::close(pipe_fds[1]);
  CHECK_FALSE(r.credentials);
  CHECK(r.error == "cannot read the peer's credentials on fd " + std::to_string(pipe_fds[0]) +
                       " (SO_PEERCRED): Socket operation on non-socket");
}
