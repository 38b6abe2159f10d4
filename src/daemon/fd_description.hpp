// SPDX-License-Identifier: Apache-2.0
#pragma once
// What an open file descriptor is, in words, for start-up errors about descriptors the daemon was
// handed (systemd's socket activation): "an AF_INET SOCK_STREAM socket listening on
// 127.0.0.1:4000", "an AF_UNIX SOCK_DGRAM socket on /run/x.sock", "a regular file, not a socket".

#include <string>

namespace sdh::daemon {

/// Never fails: a descriptor that cannot be inspected is described by the reason.
std::string describe_fd(int fd);

}  // namespace sdh::daemon
