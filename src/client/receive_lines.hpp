// SPDX-License-Identifier: Apache-2.0
#pragma once
// What has arrived from the daemon, read without waiting and cut into lines: the step shared by
// the one-shot commands and the interactive view once poll() says the socket is readable.

#include "line_splitter.hpp"
#include "unix_connection.hpp"

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

namespace sdh::client {

struct Received {
  /// data or nothing: still connected; closed or failed: the connection is over (after the
  /// lines that came before the end were passed on).
  UnixConnection::ReadStatus status = UnixConnection::ReadStatus::nothing;
  std::string error;               ///< failed only
  std::size_t overlong_lines = 0;  ///< skipped in this call
};

/// Reads until nothing more is waiting (or a bounded number of reads, so a daemon that never
/// pauses cannot starve the caller's other work) and passes every complete line to `on_line`.
Received receive_lines(UnixConnection& connection, LineSplitter& splitter,
                       const std::function<void(std::string_view)>& on_line);

}  // namespace sdh::client
