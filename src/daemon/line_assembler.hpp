// SPDX-License-Identifier: Apache-2.0
#pragma once
// Cuts a client's byte stream into command lines: `\n` ends a line, a `\r` before it is dropped,
// and a line longer than kMaxLineBytes is reported once as too long and skipped up to its
// newline, so a client that sends garbage without newlines costs a bounded buffer, never more.

#include "command_line.hpp"

#include <array>
#include <cstddef>
#include <span>
#include <string_view>

namespace sdh::daemon {

class LineAssembler {
 public:
  /// Calls `on_line(line, too_long)` for each line `bytes` completes; `line` is valid only during
  /// the call (and empty when too_long).
  template <class OnLine>
  void feed(std::span<const char> bytes, OnLine&& on_line) {
    for (const char c : bytes) {
      if (c == '\n') {
        if (skipping_) {
          on_line(std::string_view{}, true);
        } else {
          std::size_t n = length_;
          if (n > 0 && buffer_[n - 1] == '\r') --n;
          on_line(std::string_view(buffer_.data(), n), false);
        }
        length_ = 0;
        skipping_ = false;
      } else if (!skipping_) {
        // One byte of room past the limit lets "exactly kMaxLineBytes then \r\n" through.
        if (length_ == buffer_.size()) {
          skipping_ = true;
        } else {
          buffer_[length_++] = c;
        }
      }
    }
  }

  /// Bytes of an unfinished line held now.
  std::size_t pending() const { return length_; }

 private:
  std::array<char, kMaxLineBytes + 1> buffer_{};
  std::size_t length_ = 0;
  bool skipping_ = false;
};

}  // namespace sdh::daemon
