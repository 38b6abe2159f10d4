// SPDX-License-Identifier: Apache-2.0
#include "service_notifier.hpp"

#include <systemd/sd-daemon.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <sstream>

namespace sdh::daemon {

namespace {

const char* env_or_empty(const char* name) {
  const char* value = std::getenv(name);
  return value ? value : "";
}

std::string seconds_text(double s) {
  std::ostringstream out;
  out << s << " s";
  return out.str();
}

WatchdogRequest read_watchdog_request(bool under_systemd) {
  WatchdogRequest request;
  if (!under_systemd) {
    request.reason = "not under systemd (NOTIFY_SOCKET is not set)";
    return request;
  }
  std::uint64_t timeout_us = 0;
  const int r = sd_watchdog_enabled(0, &timeout_us);
  if (r < 0) {
    request.reason = std::string("WATCHDOG_USEC='") + env_or_empty("WATCHDOG_USEC") + "' WATCHDOG_PID='" +
                     env_or_empty("WATCHDOG_PID") + "' are not valid: " + std::strerror(-r);
  } else if (r == 0 && std::getenv("WATCHDOG_USEC") == nullptr) {
    request.reason = "the unit sets no WatchdogSec=";
  } else if (r == 0) {
    request.reason = std::string("WATCHDOG_PID=") + env_or_empty("WATCHDOG_PID") + " is another process (this is " +
                     std::to_string(::getpid()) + ")";
  } else {
    request.enabled = true;
    request.timeout_s = static_cast<double>(timeout_us) * 1e-6;
    // Half the timeout, as sd_watchdog_enabled(3) advises: one late ping is not yet fatal.
    request.ping_interval_s = request.timeout_s / 2.0;
  }
  return request;
}

}  // namespace

ServiceNotifier::ServiceNotifier()
    : socket_(env_or_empty("NOTIFY_SOCKET")), watchdog_(read_watchdog_request(!socket_.empty())) {}

std::string ServiceNotifier::describe() const {
  if (!under_systemd()) return "not under systemd (NOTIFY_SOCKET is not set)";
  std::string text = "notifying systemd on " + socket_ + "; ";
  if (watchdog_.enabled) {
    text += "watchdog every " + seconds_text(watchdog_.ping_interval_s) +
            " (WatchdogSec=" + seconds_text(watchdog_.timeout_s) + ")";
  } else {
    text += "no watchdog: " + watchdog_.reason;
  }
  return text;
}

NotifyResult ServiceNotifier::ready(std::string_view status) { return send_with_status("READY=1", status); }

NotifyResult ServiceNotifier::status(std::string_view status) { return send_with_status({}, status); }

NotifyResult ServiceNotifier::stopping(std::string_view status) { return send_with_status("STOPPING=1", status); }

NotifyResult ServiceNotifier::watchdog_ping() { return send("WATCHDOG=1"); }

NotifyResult ServiceNotifier::send_with_status(std::string_view assignment, std::string_view status) {
  // A newline would end the STATUS= assignment and start another one of the text's choosing.
  if (status.find('\n') != std::string_view::npos) {
    failed_.fetch_add(1, std::memory_order_relaxed);
    return {NotifyOutcome::failed, "STATUS= text must be one line, got '" + std::string(status) + "'"};
  }
  std::string message(assignment);
  if (!message.empty()) message += '\n';
  message += "STATUS=";
  message += status;
  return send(message);
}

NotifyResult ServiceNotifier::send(std::string_view assignments) {
  if (!under_systemd()) {
    return {NotifyOutcome::not_under_systemd, "not under systemd (NOTIFY_SOCKET is not set)"};
  }
  const std::string message(assignments);
  const int r = sd_notify(0, message.c_str());
  if (r > 0) {
    sent_.fetch_add(1, std::memory_order_relaxed);
    return {};
  }
  failed_.fetch_add(1, std::memory_order_relaxed);
  // 0 would mean NOTIFY_SOCKET vanished from the environment since start-up.
  const std::string reason = r < 0 ? std::strerror(-r) : "NOTIFY_SOCKET is no longer set";
  const std::string first_line = message.substr(0, message.find('\n'));
  return {NotifyOutcome::failed, "cannot notify systemd on " + socket_ + " (" + first_line + "): " + reason};
}

}  // namespace sdh::daemon
