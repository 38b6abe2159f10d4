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

}  // namespace sdh::daemon
