// SPDX-License-Identifier: Apache-2.0
#pragma once
// The daemon's latched faults, with stable codes (README "The command socket"). A fault latches
// when its cause appears and stays latched until `clear` finds the cause gone, so an operator
// always learns that something happened even when it was brief. While any fault is latched the
// daemon commands no motion: the hand holds still with whatever it grasps.

#include "link_phase.hpp"

#include <cstddef>
#include <cstdint>
#include <span>

namespace sdh::daemon {

/// Never renumber; only append.
enum class Fault : std::uint8_t {
  hand_link_timeout = 1,  ///< no joint reading for joint_link_timeout_s
  tactile_stale = 2,      ///< no tactile frame for tactile_stale_s
  bus_off = 3,            ///< a link's CAN controller went bus-off
  hand_error = 4,         ///< the joint controller refused a request (E<n>)
  joint_limit = 5,        ///< a measured angle outside p_min/p_max
  /// most of the latest joint readings disagreed with the one before them (JointReadingGate)
  joint_readings_implausible = 6,
  /// most of the latest tactile frames went back in time or held impossible texels (TactileFrameGate)
  tactile_frames_implausible = 7,
};
constexpr std::size_t kFaultCount = 7;

const char* to_string(Fault fault);
/// What makes the fault present, for an operator who asks why it does not clear.
const char* cause_of(Fault fault);

/// A set of faults as a bit mask (bit code-1), trivially copyable for the RT queues.
class FaultSet {
 public:
  constexpr FaultSet() = default;

  constexpr void add(Fault fault) { bits_ |= bit(fault); }
  constexpr void remove(Fault fault) { bits_ &= static_cast<std::uint8_t>(~bit(fault)); }
  constexpr bool has(Fault fault) const { return (bits_ & bit(fault)) != 0; }
  constexpr bool empty() const { return bits_ == 0; }
  constexpr std::uint8_t bits() const { return bits_; }
  constexpr bool operator==(const FaultSet&) const = default;

  /// Writes "name,name" (or "none") into `out` with a terminating NUL; returns the length
  /// without it. Truncates to fit. Allocation-free.
  std::size_t write_names(std::span<char> out) const;

 private:
  static constexpr std::uint8_t bit(Fault fault) {
    return static_cast<std::uint8_t>(1u << (static_cast<unsigned>(fault) - 1u));
  }
  std::uint8_t bits_ = 0;
};

/// Whether the joint link can carry targets: it is up, and neither silent nor on a controller in
/// bus-off now (`present`: the faults whose causes are present).
constexpr bool joint_link_carries(LinkPhase joint_phase, const FaultSet& present) {
  return joint_phase == LinkPhase::up && !present.has(Fault::hand_link_timeout) && !present.has(Fault::bus_off);
}

/// The release rule. With faults latched, the only motion is letting go (`releasing`: an open asked
/// for, or one under way), and only while the joint link carries it: a silent tactile controller,
/// a refused request or a finger past its limit (opening stays within the limits) must not leave an
/// object held with no way to release it. Nothing else moves until clear.
constexpr bool may_move(const FaultSet& latched, bool releasing, bool link_carries) {
  return latched.empty() || (releasing && link_carries);
}

/// Every fault in code order, for iterating.
constexpr Fault kAllFaults[kFaultCount] = {Fault::hand_link_timeout,
                                           Fault::tactile_stale,
                                           Fault::bus_off,
                                           Fault::hand_error,
                                           Fault::joint_limit,
                                           Fault::joint_readings_implausible,
                                           Fault::tactile_frames_implausible};

}  // namespace sdh::daemon
