// SPDX-License-Identifier: Apache-2.0
#pragma once
// The command socket's listening end: the one systemd passes in (socket activation through
// sdh-teleopd.socket), or else one made at the configured path. Start-up code: it allocates,
// looks up the group, and reports every problem as one sentence naming what and where.
//
// How the daemon uses it, once at start, before READY=1:
//   ListenSocket::Opened opened = ListenSocket::open(config.socket_path, config.socket_group);
//   if (!opened.socket) { journal_log(LogPriority::err, opened.error); return EXIT_FAILURE; }
//   journal_log(LogPriority::info, opened.socket->describe());
//   ... poll(opened.socket->fd()) for POLLIN, accept4(fd, ..., SOCK_NONBLOCK | SOCK_CLOEXEC) ...
// The descriptor is non-blocking and close-on-exec either way. Destroying the ListenSocket
// closes it and, when it made the file itself, removes the file (when it is still its own), so
// that a clean stop leaves nothing stale behind.

#include <sys/types.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sdh::daemon {

struct GroupLookup {
  std::optional<gid_t> gid;  ///< empty when the name is "" (the process's group is kept)
  std::string error;         ///< the group does not exist, or cannot be looked up
};

/// The group `name` (socket.group, socket.control_group), looked up through NSS; "" is no group.
GroupLookup look_up_group(const std::string& name, const std::string& key = "socket.group");

enum class ListenSocketOrigin : std::uint8_t {
  socket_activation,  ///< systemd passed it (sd_listen_fds); systemd owns the file
  created_at_path,    ///< made here: stale file removed, bound, mode 0660, group set
};

class ListenSocket {
 public:
  struct Opened;

  /// Takes the socket systemd passed, if it passed any: exactly one, a listening AF_UNIX
  /// SOCK_STREAM socket, or it is an error naming what was passed. Otherwise makes one at
  /// `path`: a stale socket file there (nothing accepts on it) is removed first, a live one
  /// is an error ("another sdh-teleopd is running on PATH"), anything else there is left alone
  /// and refused. The new socket file gets mode 0660 and the group `group`; "" keeps the
  /// process's group, and an unknown group is an error naming it. On any error nothing is left
  /// behind. Either way LISTEN_FDS and LISTEN_PID are removed from the environment.
  static Opened open(const std::string& path, const std::string& group);

  ListenSocket(ListenSocket&& other) noexcept;
  ListenSocket& operator=(ListenSocket&&) = delete;
  ListenSocket(const ListenSocket&) = delete;
  ListenSocket& operator=(const ListenSocket&) = delete;
  ~ListenSocket();

  int fd() const { return fd_; }
  ListenSocketOrigin origin() const { return origin_; }
  /// The socket's path: the one bound here, or the one systemd bound.
  const std::string& path() const { return path_; }
  /// One line for the start-up log: "command socket /run/sdh-teleop/command.sock, passed by
  /// systemd (socket activation)" or "..., created (mode 0660, group sdh-teleop)".
  std::string describe() const;

 private:
  ListenSocket(int fd, ListenSocketOrigin origin, std::string path, std::string group);
  static Opened take_passed(int passed, const std::vector<std::string>& fd_names);
  static Opened create_at(const std::string& path, const std::string& group);

  int fd_ = -1;
  ListenSocketOrigin origin_ = ListenSocketOrigin::created_at_path;
  std::string path_;
  std::string group_;  ///< created_at_path: the group given to the file
  dev_t device_ = 0;   ///< created_at_path: the file made, so that only it is removed at the end
  ino_t inode_ = 0;
};

struct ListenSocket::Opened {
  std::optional<ListenSocket> socket;
  std::string error;  ///< when there is no socket: what went wrong, naming the path or the fd
};

}  // namespace sdh::daemon
