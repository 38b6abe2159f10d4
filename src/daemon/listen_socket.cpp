// SPDX-License-Identifier: Apache-2.0
#include "listen_socket.hpp"

#include "fd_description.hpp"

#include <fcntl.h>
#include <grp.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <systemd/sd-daemon.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <utility>
#include <vector>

namespace sdh::daemon {

namespace {

/// Operators and scripts in the socket's group may connect; nobody else.
constexpr mode_t kSocketMode = 0660;

std::string system_error(const std::string& what, int error) { return what + ": " + std::strerror(error); }

/// A result under construction: the descriptor and the file are undone unless released.
class Undo {
 public:
  explicit Undo(int fd) : fd_(fd) {}
  Undo(const Undo&) = delete;
  Undo& operator=(const Undo&) = delete;
  ~Undo() {
    if (fd_ < 0) return;
    if (!path_.empty()) ::unlink(path_.c_str());
    ::close(fd_);
  }
  void remove_on_failure(const std::string& path) { path_ = path; }
  int release() { return std::exchange(fd_, -1); }

 private:
  int fd_;
  std::string path_;
};

/// Removes a socket file that nobody accepts on. Returns an error when the path is in use or is
/// not a socket; a missing file is fine.
std::string clear_stale_socket(const std::string& path, const sockaddr_un& address) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) {
    return errno == ENOENT ? std::string() : system_error("cannot inspect " + path, errno);
  }
  if (!S_ISSOCK(st.st_mode)) return path + " exists and is not a socket; it is left alone";
  const int probe = ::socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (probe < 0) return system_error("cannot make a socket to probe " + path, errno);
  const int r = ::connect(probe, reinterpret_cast<const sockaddr*>(&address), sizeof address);
  const int error = r == 0 ? 0 : errno;
  ::close(probe);
  // A full backlog (EAGAIN) is a listener too, only a busy one.
  if (r == 0 || error == EAGAIN) return "another sdh-teleopd is running on " + path;
  if (error == ENOENT) return {};  // removed meanwhile
  if (error != ECONNREFUSED) return system_error("cannot tell whether " + path + " is in use", error);
  if (::unlink(path.c_str()) != 0 && errno != ENOENT) {
    return system_error("cannot remove the stale socket " + path, errno);
  }
  return {};
}

}  // namespace

GroupLookup look_up_group(const std::string& name, const std::string& key) {
  if (name.empty()) return {};
  const long size = ::sysconf(_SC_GETGR_R_SIZE_MAX);
  std::vector<char> buffer(size > 0 ? static_cast<std::size_t>(size) : 16384);
  for (;;) {
    struct group entry {};
    struct group* found = nullptr;
    const int r = ::getgrnam_r(name.c_str(), &entry, buffer.data(), buffer.size(), &found);
    if (r == ERANGE) {
      buffer.resize(buffer.size() * 2);
      continue;
    }
    if (r != 0) return {std::nullopt, system_error("group '" + name + "' (" + key + "): cannot look it up", r)};
    if (!found) {
      return {std::nullopt, std::string(key == "socket.group" ? "socket group '" : "group '") + name +
                                "' does not exist (" + key + " in the configuration; \"\" " +
                                (key == "socket.group" ? "keeps the daemon's own group)" : "lets every peer control)")};
    }
    return {entry.gr_gid, {}};
  }
}

ListenSocket::Opened ListenSocket::open(const std::string& path, const std::string& group) {
  char** names = nullptr;
  const int passed = sd_listen_fds_with_names(1, &names);
  std::vector<std::string> fd_names;
  for (char** name = names; name && *name; ++name) {
    fd_names.emplace_back(*name);
    std::free(*name);
  }
  std::free(names);
  if (passed < 0) {
    return {std::nullopt, system_error("the sockets systemd passed (LISTEN_FDS, LISTEN_PID) cannot be taken", -passed)};
  }
  return passed == 0 ? create_at(path, group) : take_passed(passed, fd_names);
}

ListenSocket::Opened ListenSocket::take_passed(int passed, const std::vector<std::string>& fd_names) {
  if (passed > 1) {
    std::string listing;
    for (int i = 0; i < passed; ++i) {
      const int fd = SD_LISTEN_FDS_START + i;
      listing += (i ? "; fd " : "fd ") + std::to_string(fd) + " ";
      if (static_cast<std::size_t>(i) < fd_names.size()) listing += "'" + fd_names[i] + "' ";
      listing += describe_fd(fd);
    }
    return {std::nullopt, "systemd passed " + std::to_string(passed) + " sockets (" + listing +
                              "); sdh-teleopd takes exactly one, its command socket (check the ListenStream= "
                              "lines of sdh-teleopd.socket)"};
  }
  const int fd = SD_LISTEN_FDS_START;
  if (sd_is_socket_unix(fd, SOCK_STREAM, 1, nullptr, 0) <= 0) {
    return {std::nullopt, "the socket systemd passed (fd " + std::to_string(fd) +
                              ") must be a listening AF_UNIX SOCK_STREAM socket, but it is " + describe_fd(fd)};
  }
  // sd_listen_fds has made it close-on-exec; the socket unit may have left it blocking.
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags | O_NONBLOCK) != 0) {
    return {std::nullopt, system_error("the socket systemd passed (fd " + std::to_string(fd) + ")", errno)};
  }
  sockaddr_un bound{};
  socklen_t length = sizeof bound;
  std::string bound_path = "(unnamed)";
  if (::getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &length) == 0 && bound.sun_path[0] != '\0') {
    bound_path = std::string(bound.sun_path, ::strnlen(bound.sun_path, sizeof bound.sun_path));
  }
  return {ListenSocket(fd, ListenSocketOrigin::socket_activation, bound_path, {}), {}};
}

ListenSocket::Opened ListenSocket::create_at(const std::string& path, const std::string& group) {
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  if (path.empty()) return {std::nullopt, "socket path is empty (socket.path in the configuration)"};
  if (path.size() >= sizeof address.sun_path) {
    return {std::nullopt, "socket path " + path + " is " + std::to_string(path.size()) +
                              " bytes long; a Unix socket path has at most " +
                              std::to_string(sizeof address.sun_path - 1)};
  }
  std::memcpy(address.sun_path, path.data(), path.size());
  GroupLookup gid = look_up_group(group);
  if (!gid.error.empty()) return {std::nullopt, gid.error};
  if (std::string stale = clear_stale_socket(path, address); !stale.empty()) return {std::nullopt, stale};

  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) return {std::nullopt, system_error("cannot make a Unix socket for " + path, errno)};
  Undo undo(fd);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    const int error = errno;
    std::string message = system_error("cannot bind " + path, error);
    if (error == ENOENT) message += " (its directory does not exist)";
    if (error == EADDRINUSE) message += " (another process has just made it)";
    return {std::nullopt, message};
  }
  undo.remove_on_failure(path);
  // Nobody can connect before listen(), so mode and group are right before anyone can.
  if (::chmod(path.c_str(), kSocketMode) != 0) {
    return {std::nullopt, system_error("cannot set mode 0660 on " + path, errno)};
  }
  struct stat made {};
  if (::lstat(path.c_str(), &made) != 0) return {std::nullopt, system_error("cannot inspect " + path, errno)};
  if (gid.gid && made.st_gid != *gid.gid && ::chown(path.c_str(), static_cast<uid_t>(-1), *gid.gid) != 0) {
    return {std::nullopt, system_error("cannot give " + path + " to group " + group, errno) +
                              " (the daemon must be a member of " + group + ")"};
  }
  if (::listen(fd, SOMAXCONN) != 0) return {std::nullopt, system_error("cannot listen on " + path, errno)};
  ListenSocket socket(undo.release(), ListenSocketOrigin::created_at_path, path, group);
  socket.device_ = made.st_dev;
  socket.inode_ = made.st_ino;
  return {std::move(socket), {}};
}

ListenSocket::ListenSocket(int fd, ListenSocketOrigin origin, std::string path, std::string group)
    : fd_(fd), origin_(origin), path_(std::move(path)), group_(std::move(group)) {}

ListenSocket::ListenSocket(ListenSocket&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      origin_(other.origin_),
      path_(std::move(other.path_)),
      group_(std::move(other.group_)),
      device_(other.device_),
      inode_(other.inode_) {}

ListenSocket::~ListenSocket() {
  if (fd_ < 0) return;
  if (origin_ == ListenSocketOrigin::created_at_path) {
    // Only the file made here: if someone removed it by hand, a second daemon may own the path now.
    struct stat st {};
    if (::lstat(path_.c_str(), &st) == 0 && st.st_dev == device_ && st.st_ino == inode_) {
      ::unlink(path_.c_str());
    }
  }
  ::close(fd_);
}

std::string ListenSocket::describe() const {
  if (origin_ == ListenSocketOrigin::socket_activation) {
    return "command socket " + path_ + ", passed by systemd (socket activation)";
  }
  return "command socket " + path_ + ", created (mode 0660, group " + (group_.empty() ? "of the daemon" : group_) + ")";
}

}  // namespace sdh::daemon
