#include "peer_credentials.hpp"

#include <pwd.h>
#include <sys/socket.h>
#include <unistd.h>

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

}  // namespace

PeerCredentialsResult read_peer_credentials(int fd) {
  ucred cred{};
  socklen_t length = sizeof cred;
  if (::getsockopt(fd, SOL_SOCKET, SO_PEERCRED, &cred, &length) != 0) {
    return {std::nullopt, "cannot read the peer's credentials on fd " + std::to_string(fd) +
                              " (SO_PEERCRED): " + std::strerror(errno)};
  }
  return {PeerCredentials{cred.pid, cred.uid, cred.gid, user_name(cred.uid)}, {}};
}

std::string describe(const PeerCredentials& peer) {
  return "pid " + std::to_string(peer.pid) + ", uid " + std::to_string(peer.uid) + " (" +
         (peer.user.empty() ? "no user name" : peer.user) + "), gid " + std::to_string(peer.gid);
}

}  // namespace sdh::daemon
