// SPDX-License-Identifier: Apache-2.0
#pragma once
// How far one of the hand's links has come: as the operator sees it in `watch` and `status`.

#include <cstdint>

namespace sdh::daemon {

enum class LinkPhase : std::uint8_t {
  down = 0,     ///< no connection (TCP not connected, CAN bus-off)
  bringup = 1,  ///< connected, the controller being set up (or retried after a failure)
  up = 2,       ///< readings flowing
};

constexpr const char* to_string(LinkPhase phase) {
  switch (phase) {
    case LinkPhase::down: return "down";
    case LinkPhase::bringup: return "bringup";
    case LinkPhase::up: return "up";
  }
  return "unknown";
}

/// Whether the hand's axes may move: bring-up only reads the hand, so they stay as it found them
/// until an operator's first close or open powers them and turns the base to the opposed
/// posture (README "No motion nobody asked for").
enum class AxesState : std::uint8_t {
  off = 0,       ///< not all powered, or the base not at the opposed posture: nothing is commanded
  powering = 1,  ///< an operator's command is powering them and turning the base
  ready = 2,     ///< powered and opposed: the core's targets go out
};

constexpr const char* to_string(AxesState state) {
  switch (state) {
    case AxesState::off: return "off";
    case AxesState::powering: return "powering";
    case AxesState::ready: return "ready";
  }
  return "unknown";
}

}  // namespace sdh::daemon
