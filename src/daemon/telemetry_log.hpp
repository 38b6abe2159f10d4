// SPDX-License-Identifier: Apache-2.0
#pragma once
// The journal's view of the control thread: what an operator reading `journalctl -u sdh-teleopd`
// needs to know happened, taken from every telemetry record the socket thread drains. Faults
// latched and cleared, each link coming up, lost, and staying down, a close or open waiting for the axes (taken, run,
// or dropped and why), and the core's events that change what the hand does (grasped, object
// lost, a close or move that timed out, refused turns with their reason).
// The frequent, expected events (a turn step started or done, a force adjustment) are left to
// `watch`.

#include "faults.hpp"
#include "message_ids.hpp"
#include "telemetry.hpp"

#include <string>

namespace sdh::daemon {

class TelemetryLog {
 public:
  /// `joints` and `tactile` describe the links for the messages ("vcan0 0x42/0x43").
  TelemetryLog(const std::string& joints, const std::string& tactile, double silent_link_report_s);

  /// Logs what record `t` shows that the previous one did not.
  void update(const Telemetry& t);

 private:
  /// How long a link has not been up, and whether that was said.
  struct Silence {
    double since_s = -1.0;
    bool said = false;
  };
  /// One link: whether it was up in the record before, and what to call it.
  struct LinkWatch {
    std::string name;  ///< "joint link"
    std::string what;  ///< "the joint controller on vcan0 0x42/0x43"
    struct {
      LogEvent up, lost, silent;
    } events;
    bool up = false;
    Silence silence{};
  };
  /// Logs the link coming up, going down from up, and staying down for silent_link_report_s.
  void watch_link(LinkWatch& link, LinkPhase phase, int last_errno, double now_s) const;
  void log_after_axes(const Telemetry& t);
  static void log_event(const Telemetry& t);

  double silent_link_report_s_;
  LinkWatch joint_link_;
  LinkWatch tactile_link_;
  FaultSet faults_{};
  Command after_axes_ = Command::none;
};

}  // namespace sdh::daemon
