// SPDX-License-Identifier: Apache-2.0
#include "fd_description.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>

#include <cerrno>
#include <cstddef>
#include <cstring>

namespace sdh::daemon {

namespace {

std::string family_name(int family) {
  switch (family) {
    case AF_UNIX: return "AF_UNIX";
    case AF_INET: return "AF_INET";
    case AF_INET6: return "AF_INET6";
    case AF_NETLINK: return "AF_NETLINK";
    case AF_PACKET: return "AF_PACKET";
    case AF_CAN: return "AF_CAN";
    default: return "address family " + std::to_string(family);
  }
}

std::string type_name(int type) {
  switch (type) {
    case SOCK_STREAM: return "SOCK_STREAM";
    case SOCK_DGRAM: return "SOCK_DGRAM";
    case SOCK_SEQPACKET: return "SOCK_SEQPACKET";
    case SOCK_RAW: return "SOCK_RAW";
    default: return "socket type " + std::to_string(type);
  }
}

const char* file_kind(mode_t mode) {
  if (S_ISREG(mode)) return "a regular file";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a pipe";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  return "not a socket";
}

/// " on ADDRESS" for the addresses worth naming, else "".
std::string local_address(int fd) {
  sockaddr_storage address{};
  socklen_t length = sizeof address;
  if (::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) != 0) return "";
  char text[INET6_ADDRSTRLEN] = {};
  switch (address.ss_family) {
    case AF_UNIX: {
      const auto& un = reinterpret_cast<const sockaddr_un&>(address);
      const std::size_t header = offsetof(sockaddr_un, sun_path);
      const std::size_t path_bytes = length > header ? length - header : 0;
      if (path_bytes == 0) return " (unnamed)";
      if (un.sun_path[0] == '\0') return " on @" + std::string(un.sun_path + 1, path_bytes - 1);  // abstract
      return " on " + std::string(un.sun_path, ::strnlen(un.sun_path, path_bytes));
    }
    case AF_INET: {
      const auto& in = reinterpret_cast<const sockaddr_in&>(address);
      ::inet_ntop(AF_INET, &in.sin_addr, text, sizeof text);
      return " on " + std::string(text) + ":" + std::to_string(ntohs(in.sin_port));
    }
    case AF_INET6: {
      const auto& in6 = reinterpret_cast<const sockaddr_in6&>(address);
      ::inet_ntop(AF_INET6, &in6.sin6_addr, text, sizeof text);
      return " on [" + std::string(text) + "]:" + std::to_string(ntohs(in6.sin6_port));
    }
    default: return "";
  }
}

int socket_option(int fd, int option) {
  int value = -1;
  socklen_t length = sizeof value;
  return ::getsockopt(fd, SOL_SOCKET, option, &value, &length) == 0 ? value : -1;
}

}  // namespace

std::string describe_fd(int fd) {
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    return "fd " + std::to_string(fd) + ", which cannot be inspected: " + std::strerror(errno);
  }
  if (!S_ISSOCK(st.st_mode)) return std::string(file_kind(st.st_mode)) + ", not a socket";
  const int family = socket_option(fd, SO_DOMAIN);
  const int type = socket_option(fd, SO_TYPE);
  const bool listening = socket_option(fd, SO_ACCEPTCONN) == 1;
  // "an": every family name is read "ay-eff ..." or "address family ...".
  return "an " + family_name(family) + " " + type_name(type) + " socket" + (listening ? " listening" : "") +
         local_address(fd);
}

}  // namespace sdh::daemon
