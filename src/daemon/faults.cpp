// SPDX-License-Identifier: Apache-2.0
#include "faults.hpp"

#include <cstring>

namespace sdh::daemon {

const char* to_string(Fault fault) {
  switch (fault) {
    case Fault::hand_link_timeout: return "hand_link_timeout";
    case Fault::tactile_stale: return "tactile_stale";
    case Fault::bus_off: return "bus_off";
    case Fault::hand_error: return "hand_error";
    case Fault::joint_limit: return "joint_limit";
    case Fault::joint_readings_implausible: return "joint_readings_implausible";
    case Fault::tactile_frames_implausible: return "tactile_frames_implausible";
  }
  return "unknown";
}

const char* cause_of(Fault fault) {
  switch (fault) {
    case Fault::hand_link_timeout: return "no joint reading for joint_link_timeout_s";
    case Fault::tactile_stale: return "no tactile frame for tactile_stale_s";
    case Fault::bus_off: return "a CAN controller is bus-off";
    case Fault::hand_error: return "the joint controller refused a request";
    case Fault::joint_limit: return "a measured angle is outside the hand's limits";
    case Fault::joint_readings_implausible:
      return "most of the latest joint readings moved further than the hand can between two readings";
    case Fault::tactile_frames_implausible:
      return "most of the latest tactile frames went back in time or held texels no pad can measure";
  }
  return "unknown";
}

std::size_t FaultSet::write_names(std::span<char> out) const {
  if (out.empty()) return 0;
  std::size_t used = 0;
  const auto append = [&](const char* text) {
    const std::size_t n = std::strlen(text);
    const std::size_t room = out.size() - 1 - used;
    const std::size_t take = n < room ? n : room;
    std::memcpy(out.data() + used, text, take);
    used += take;
  };
  if (empty()) append("none");
  bool first = true;
  for (const Fault fault : kAllFaults) {
    if (!has(fault)) continue;
    if (!first) append(",");
    append(to_string(fault));
    first = false;
  }
  out[used] = '\0';
  return used;
}

}  // namespace sdh::daemon
