// SPDX-License-Identifier: Apache-2.0
#pragma once
// Who is on the other end of a connected Unix socket, as the kernel recorded it when the peer
// connected (SO_PEERCRED): for the daemon's "client N connected" log line, so that every command
// on the hand can be traced to a user and a process.
//
// How the daemon uses it, on its client thread, right after accept4():
//   PeerCredentialsResult peer = read_peer_credentials(client_fd);
//   journal_log(LogPriority::info, "client 3 connected: " + describe(*peer.credentials),
//               {{"PEER_PID", ...}, {"PEER_UID", ...}, {"PEER_USER", ...}});
// The user name is looked up through NSS (getpwuid_r), which may read files or ask a service:
// not for the real-time thread.

#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

namespace sdh::daemon {

struct PeerCredentials {
  pid_t pid = 0;
  uid_t uid = 0;
  gid_t gid = 0;
  std::string user;  ///< the name of uid; empty when it has none
  /// The peer's supplementary groups when it connected (SO_PEERGROUPS); empty when the kernel
  /// gave none.
  std::vector<gid_t> groups;
};

/// Whether the peer was in `group` when it connected: its primary group or a supplementary one.
bool in_group(const PeerCredentials& peer, gid_t group);

struct PeerCredentialsResult {
  std::optional<PeerCredentials> credentials;
  std::string error;  ///< when there are none: the fd and the system's reason
};

/// The credentials of the peer connected to `fd`, a Unix stream socket (a connection accepted
/// from the listening socket, or one end of a socketpair).
PeerCredentialsResult read_peer_credentials(int fd);

/// "pid 1234, uid 1000 (alice), gid 1000"; "uid 4242 (no user name)" when it has no name.
std::string describe(const PeerCredentials& peer);

}  // namespace sdh::daemon
