// SPDX-License-Identifier: Apache-2.0
#include "peer_credentials.hpp"

#include <pwd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <vector>

namespace sdh::daemon {

namespace {

std::string user_name(uid_t uid) {
  const long size = ::sysconf(_SC_GETPW_R_SIZE_MAX);
  std::vector<char> buffer(size > 0 ? static_cast<std::size_t>(size) : 16384);
  for (;;) {
    passwd entry{};
    passwd* found = nullptr;
    const int r = ::getpwuid_r(uid, &entry, buffer.data(), buffer.size(), &found);
    if (r == ERANGE) {
      buffer.resize(buffer.size() * 2);
      continue;
    }
    // A failed lookup only costs the log line its name; the numeric uid is still there.
    return r == 0 && found ? std::string(entry.pw_name) : std::string();
  }
}

/// The supplementary groups the peer had when it connected. The kernel says how much room they
/// need when the first guess is too small (ERANGE with the length set).
std::vector<gid_t> peer_groups(int fd) {
  std::vector<gid_t> groups(32);
  for (int attempt = 0; attempt < 2; ++attempt) {
    socklen_t length = static_cast<socklen_t>(groups.size() * sizeof(gid_t));
    if (::getsockopt(fd, SOL_SOCKET, SO_PEERGROUPS, groups.data(), &length) == 0) {
      groups.resize(length / sizeof(gid_t));
      return groups;
    }
    if (errno != ERANGE) break;
    groups.resize(length / sizeof(gid_t) + 1);
  }
  return {};
}

}  // namespace

PeerCredentialsResult read_peer_credentials(int fd) {
  ucred cred{};
  socklen_t length = sizeof cred;
  if (::getsockopt(fd, SOL_SOCKET, SO_PEERCRED, &cred, &length) != 0) {
    return {std::nullopt, "cannot read the peer's credentials on fd " + std::to_string(fd) +
                              " (SO_PEERCRED): " + std::strerror(errno)};
  }
  return {PeerCredentials{cred.pid, cred.uid, cred.gid, user_name(cred.uid), peer_groups(fd)}, {}};
}

bool in_group(const PeerCredentials& peer, gid_t group) {
  return peer.gid == group || std::find(peer.groups.begin(), peer.groups.end(), group) != peer.groups.end();
}

std::string describe(const PeerCredentials& peer) {
  return "pid " + std::to_string(peer.pid) + ", uid " + std::to_string(peer.uid) + " (" +
         (peer.user.empty() ? "no user name" : peer.user) + "), gid " + std::to_string(peer.gid);
}

}  // namespace sdh::daemon
