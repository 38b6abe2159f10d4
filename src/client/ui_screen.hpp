// SPDX-License-Identifier: Apache-2.0
#pragma once
// The interactive view's terminal, with ncurses: taken over full-screen on construction and
// given back on destruction (so also when an exception unwinds past it), the model's rows drawn
// in colour, and the keys read without waiting.

#include "ui_model.hpp"

#include <optional>
#include <vector>

namespace sdh::client {

struct Key {
  enum class Kind : unsigned char { action, quit, resize, other };
  Kind kind = Kind::other;
  Action action = Action::stop;  ///< action only
};

class Screen {
 public:
  /// Throws std::runtime_error when the terminal cannot be set up (no TERM, not a terminal).
  Screen();
  Screen(const Screen&) = delete;
  Screen& operator=(const Screen&) = delete;
  ~Screen();

  void draw(const std::vector<ViewRow>& rows);
  /// The next key waiting, or none.
  std::optional<Key> read_key();
};

}  // namespace sdh::client
