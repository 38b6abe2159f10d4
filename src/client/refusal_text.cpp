// SPDX-License-Identifier: Apache-2.0
#include "refusal_text.hpp"

#include <array>
#include <utility>

namespace sdh::client {

namespace {

// The limits are the refusals every session judge counts as "the object reached a limit"
// (tests/acceptance.toml); the client's tests hold the two lists together.
constexpr std::array<std::pair<std::string_view, std::string_view>, 12> kTexts{{
    {"friction", "limit: friction cone"},
    {"joint_limit", "limit: joint range"},
    {"unreachable", "limit: finger workspace"},
    {"pad_edge", "limit: pad edge"},
    {"not_grasped", "refused: nothing grasped"},
    {"busy", "refused: a step is under way"},
    {"already_closing", "refused: already closing"},
    {"already_opening", "refused: already opening"},
    {"already_grasped", "refused: already holding"},
    {"stale_input", "refused: readings too old"},
    {"no_contact", "refused: a pad feels no contact"},
    {"slip", "refused: slipped, waiting for a still grip"},
}};

}  // namespace

std::string refusal_text(std::string_view name) {
  for (const auto& [known, text] : kTexts) {
    if (known == name) return std::string(text);
  }
  return "refused: " + std::string(name);
}

std::string_view refusal_of_message(std::string_view message) {
  constexpr std::string_view kMarker = "refused: ";
  const std::size_t at = message.rfind(kMarker);
  return at == std::string_view::npos ? message : message.substr(at + kMarker.size());
}

}  // namespace sdh::client
