// SPDX-License-Identifier: Apache-2.0
#pragma once
// Services a byte channel over a real descriptor until something holds, for the channels' tests.

#include "sdh/link/byte_channel.hpp"

#include <unistd.h>

#include <chrono>
#include <functional>

namespace sdh::test {

/// Services `channel` until `done` holds or two seconds pass; returns whether it held.
inline bool service_until(link::ByteChannel& channel, const std::function<bool()>& done) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (std::chrono::steady_clock::now() < deadline) {
    channel.service();
    if (done()) return true;
    ::usleep(1000);
  }
  return false;
}

}  // namespace sdh::test
