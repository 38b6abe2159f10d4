// SPDX-License-Identifier: Apache-2.0
#include "request.hpp"

namespace sdh::client {

const char* to_string(Verb verb) {
  switch (verb) {
    case Verb::close: return "close";
    case Verb::open: return "open";
    case Verb::cw: return "cw";
    case Verb::ccw: return "ccw";
    case Verb::stop: return "stop";
    case Verb::status: return "status";
    case Verb::watch: return "watch";
    case Verb::clear: return "clear";
    case Verb::help: return "help";
    case Verb::dump: return "dump";
  }
  return "unknown";
}

bool is_turn(Verb verb) { return verb == Verb::cw || verb == Verb::ccw; }

std::string to_line(const Request& request) {
  std::string line = to_string(request.verb);
  // The count is written even when it is the daemon's default of 1: one form for every turn.
  if (is_turn(request.verb)) line += " " + std::to_string(request.steps);
  if (request.verb == Verb::status && request.json) line += " --json";
  line += '\n';
  return line;
}

}  // namespace sdh::client
