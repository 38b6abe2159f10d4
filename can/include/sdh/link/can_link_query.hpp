// SPDX-License-Identifier: Apache-2.0
#pragma once
// Asks the kernel over rtnetlink (RTM_GETLINK) what a CAN interface is: kind, bitrate, state.
// Blocking for at most a second, and allocating: for start-up, never for the real-time loop.

#include "sdh/link/can_link_info.hpp"

#include <string>

namespace sdh::link {

/// The interface's rtnetlink record, or an error naming the interface and the reason.
ParsedLinkInfo query_can_link(const std::string& interface);

}  // namespace sdh::link
