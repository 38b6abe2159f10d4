// SPDX-License-Identifier: Apache-2.0
#include "sdh/codes.hpp"

namespace sdh {

const char* to_string(State state) {
  switch (state) {
    case State::init: return "init";
    case State::close: return "close";
    case State::open: return "open";
    case State::grasp: return "grasp";
    case State::turn_cw: return "turn_cw";
    case State::turn_ccw: return "turn_ccw";
    case State::move: return "move";
  }
  return "unknown";
}

const char* to_string(Command command) {
  switch (command) {
    case Command::none: return "none";
    case Command::close: return "close";
    case Command::open: return "open";
    case Command::turn_cw: return "cw";
    case Command::turn_ccw: return "ccw";
  }
  return "unknown";
}

const char* to_string(Refusal refusal) {
  switch (refusal) {
    case Refusal::none: return "none";
    case Refusal::not_grasped: return "not_grasped";
    case Refusal::busy: return "busy";
    case Refusal::already_closing: return "already_closing";
    case Refusal::already_opening: return "already_opening";
    case Refusal::already_grasped: return "already_grasped";
    case Refusal::unreachable: return "unreachable";
    case Refusal::joint_limit: return "joint_limit";
    case Refusal::friction: return "friction";
    case Refusal::stale_input: return "stale_input";
    case Refusal::no_contact: return "no_contact";
    case Refusal::pad_edge: return "pad_edge";
    case Refusal::slip: return "slip";
  }
  return "unknown";
}

const char* to_string(Event event) {
  switch (event) {
    case Event::none: return "none";
    case Event::grasped: return "grasped";
    case Event::nothing_grasped: return "nothing_grasped";
    case Event::close_timeout: return "close_timeout";
    case Event::object_lost: return "object_lost";
    case Event::opened: return "opened";
    case Event::move_done: return "move_done";
    case Event::move_timeout: return "move_timeout";
    case Event::turn_refused: return "turn_refused";
    case Event::force_adjusted: return "force_adjusted";
    case Event::turn_started: return "turn_started";
    case Event::slip: return "slip";
  }
  return "unknown";
}

}  // namespace sdh
