// SPDX-License-Identifier: Apache-2.0
#include "socket_settings.hpp"

namespace sdh::daemon {

ServerSettings socket_settings(const DaemonConfig& config) {
  ServerSettings s;
  s.max_clients = static_cast<std::size_t>(config.socket_max_clients);
  s.control_slots = static_cast<std::size_t>(config.socket_control_slots);
  s.max_pending_replies = static_cast<std::size_t>(config.socket_max_pending_replies);
  s.max_requests_in_flight = static_cast<std::size_t>(config.socket_max_requests_in_flight);
  s.stop_open_reserve = static_cast<std::size_t>(config.socket_stop_open_reserve);
  s.idle_timeout_s = config.socket_idle_timeout_s;
  s.control_idle_timeout_s = config.socket_control_idle_timeout_s;
  s.max_accepts_per_s = config.socket_max_accepts_per_s;
  s.log_lines_per_window = static_cast<std::size_t>(config.socket_log_lines_per_window);
  s.log_window_s = config.socket_log_window_s;
  return s;
}

}  // namespace sdh::daemon
