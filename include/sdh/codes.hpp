// SPDX-License-Identifier: Apache-2.0
#pragma once
// The core's states, operator commands, refusal reasons and events, with stable numeric codes.
// These numbers appear in telemetry, recordings and the command socket: never renumber one,
// only append. Names are what the daemon and the client print.

#include <cstdint>

namespace sdh {

/// The seven states of the paper's Fig. 2.
enum class State : std::uint8_t {
  init = 0,      ///< no object held; waiting for close
  close = 1,     ///< closing until both pads feel the desired force
  open = 2,      ///< opening to the open pose, releasing whatever is held
  grasp = 3,     ///< object held, force regulated, waiting for a command
  turn_cw = 4,   ///< computing the next clockwise step
  turn_ccw = 5,  ///< computing the next counter-clockwise step
  move = 6,      ///< executing a computed step
};

/// The operator's four keys, and "nothing this step".
enum class Command : std::uint8_t {
  none = 0,
  close = 1,     ///< K_c
  open = 2,      ///< K_o
  turn_cw = 3,   ///< K_tc
  turn_ccw = 4,  ///< K_tcc
};

/// Why a command was not carried out, or why a computed turn was not executed.
enum class Refusal : std::uint8_t {
  none = 0,
  not_grasped = 1,      ///< a turn while nothing is held
  busy = 2,             ///< a turn or close while a step is being computed or executed
  already_closing = 3,  ///< close while closing
  already_opening = 4,  ///< open while opening
  already_grasped = 5,  ///< close while holding
  unreachable = 6,      ///< the next contact points are outside the fingers' workspace
  joint_limit = 7,      ///< reaching them needs a joint beyond its limit
  friction = 8,         ///< S_G false: the next configuration would let the object slip
  stale_input = 9,      ///< the joint or tactile readings are too old to act on
  no_contact = 10,      ///< a pad does not feel the object
  pad_edge = 11,        ///< a contact is, or would roll to, within the margin of its pad's end or edge
  slip = 12,            ///< the object slipped lately; turns wait until the grip is still again
};

/// Things that happened in a step, for telemetry and the operator.
enum class Event : std::uint8_t {
  none = 0,
  grasped = 1,          ///< close reached the desired force on both pads: S_close → S_grasp
  nothing_grasped = 2,  ///< close reached the closed pose without an object: reopening
  close_timeout = 3,    ///< close took too long without a grasp: reopening
  object_lost = 4,      ///< the grasp force vanished while holding: S_init, no more turning
  opened = 5,           ///< the open pose was reached: S_init
  move_done = 6,        ///< a turn step's motion settled: S_move → S_grasp
  move_timeout = 7,     ///< a motion did not settle in time; back to S_grasp anyway
  turn_refused = 8,     ///< a computed turn was not executed; the refusal says why
  force_adjusted = 9,   ///< holding idle, the squeeze changed to bring the force into band
  turn_started = 10,    ///< a computed turn passed all checks: S_turn → S_move
  slip = 11,            ///< the object slipped on the pads; Outputs::slip says how
};

const char* to_string(State state);
const char* to_string(Command command);
const char* to_string(Refusal refusal);
const char* to_string(Event event);

}  // namespace sdh
