// SPDX-License-Identifier: Apache-2.0
#pragma once
// The daemon's byte stream cut into lines: one reply or one JSON telemetry line each, ended by
// `\n` (a `\r` before it dropped), arriving in chunks of any size. The buffer is bounded: a line
// longer than the bound is skipped up to its newline and counted, so a daemon gone wrong cannot
// make the client grow without limit.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

namespace sdh::client {

/// The daemon drops a client whose replies outgrow a 64 KiB output buffer, so no line it sends
/// can be longer.
constexpr std::size_t kMaxReceivedLineBytes = 64 * 1024;

class LineSplitter {
 public:
  explicit LineSplitter(std::size_t max_line_bytes = kMaxReceivedLineBytes) : max_line_bytes_(max_line_bytes) {}

  /// Takes the next bytes of the stream and calls `on_line` with every line they complete, in
  /// order, without its `\n` and a `\r` before it. Returns how many overlong lines were skipped
  /// within these bytes (each is counted once, when its newline arrives).
  std::size_t feed(std::string_view bytes, const std::function<void(std::string_view)>& on_line);

  /// Bytes of an unfinished line held back (a line cut short when the stream ends).
  std::size_t pending_bytes() const { return skipping_ ? 0 : partial_.size(); }
  std::uint64_t overlong_lines() const { return overlong_lines_; }
  /// Forgets any unfinished line: for a new connection.
  void reset();

 private:
  std::size_t max_line_bytes_;
  std::string partial_;    ///< the current line so far, at most max_line_bytes_ + 1 (a `\r`)
  bool skipping_ = false;  ///< inside an overlong line, until its newline
  std::uint64_t overlong_lines_ = 0;
};

}  // namespace sdh::client
