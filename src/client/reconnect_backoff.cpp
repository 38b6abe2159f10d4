// SPDX-License-Identifier: Apache-2.0
#include "reconnect_backoff.hpp"

#include <algorithm>

namespace sdh::client {

double ReconnectBackoff::after_failure_s() {
  const double wait_s = next_s_;
  next_s_ = std::min(next_s_ * 2.0, timing_.max_s);
  return wait_s;
}

}  // namespace sdh::client
