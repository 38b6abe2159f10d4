// SPDX-License-Identifier: Apache-2.0
#include "line_splitter.hpp"

namespace sdh::client {

std::size_t LineSplitter::feed(std::string_view bytes, const std::function<void(std::string_view)>& on_line) {
  std::size_t overlong = 0;
  while (!bytes.empty()) {
    const std::size_t newline = bytes.find('\n');
    const std::string_view piece = bytes.substr(0, newline);
    if (!skipping_) {
      // A `\r` that will be dropped may sit beyond the bound, so one byte more is kept.
      if (partial_.size() + piece.size() > max_line_bytes_ + 1) {
        skipping_ = true;
        partial_.clear();
      } else {
        partial_.append(piece);
      }
    }
    if (newline == std::string_view::npos) break;
    bytes.remove_prefix(newline + 1);

    if (!skipping_ && !partial_.empty() && partial_.back() == '\r') partial_.pop_back();
    if (skipping_ || partial_.size() > max_line_bytes_) {
      ++overlong;
      ++overlong_lines_;
    } else {
      on_line(partial_);
    }
    skipping_ = false;
    partial_.clear();
  }
  return overlong;
}

void LineSplitter::reset() {
  partial_.clear();
  skipping_ = false;
}

}  // namespace sdh::client
