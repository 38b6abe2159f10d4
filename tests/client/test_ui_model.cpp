// SPDX-License-Identifier: Apache-2.0
// What the interactive view shows from telemetry and replies, and which keys it sends.
#include "ui_model.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace sdh::client;

namespace {

const ViewRow& row(const std::vector<ViewRow>& rows, const std::string& label) {
  for (const ViewRow& r : rows) {
    if (r.label == label) return r;
  }
  FAIL("no row " << label);
  return rows.front();
}

std::string value(const UiModel& m, const std::string& label) { return row(m.rows(), label).value; }
Tone tone(const UiModel& m, const std::string& label) { return row(m.rows(), label).tone; }

std::string telemetry(const std::string& refusal = "none", const std::string& event = "none", int queued = 0,
                      const std::string& faults = "[]") {
  return "{\"tick\":42,\"time_s\":12.500,\"state\":\"grasp\",\"command\":\"none\",\"event\":\"" + event +
         "\",\"refusal\":\"" + refusal +
         "\",\"grasped\":true,\"orientation_deg\":-14.880,\"pad_force_n\":[2.250,1.980],"
         "\"grasp_force_n\":2.1125,\"s_f\":true,\"s_g\":false,\"joints_deg\":[-10.000,20.000,5.000,-2.500],"
         "\"targets_deg\":[-9.000,21.000,6.000,-1.500],\"squeeze_mm\":0.250,\"queued_steps\":" +
         std::to_string(queued) + ",\"faults\":" + faults +
         ",\"joint_link\":\"up\",\"tactile_link\":\"bringup\",\"joints_age_s\":0.002,\"tactile_age_s\":0."
         "250}";
}

/// A model connected and subscribed.
UiModel watching() {
  UiModel m("/run/test.sock");
  CHECK(m.on_connected() == Request{Verb::watch});
  m.on_line("ok watch");
  return m;
}

}  // namespace

TEST_CASE("the estimate shows its uncertainty, and says when it is no longer trusted", "[client][ui]") {
  UiModel m = watching();
  std::string line = telemetry();
  line.insert(line.size() - 1, ",\"orientation_uncertainty_deg\":0.420,\"orientation_trusted\":true");
  m.on_line(line);
  CHECK(value(m, "orientation φ") == "-14.88° ± 0.4°");
  CHECK(tone(m, "orientation φ") == Tone::normal);
  line = telemetry();
  line.insert(line.size() - 1, ",\"orientation_uncertainty_deg\":2.600,\"orientation_trusted\":false");
  m.on_line(line);
  CHECK(value(m, "orientation φ") == "-14.88° ± 2.6°  not trusted");
  CHECK(tone(m, "orientation φ") == Tone::warning);
}

TEST_CASE("a telemetry line fills the view", "[client][ui]") {
  UiModel m = watching();
  CHECK(value(m, "daemon") == "connected to /run/test.sock");
  CHECK(value(m, "state") == "waiting for telemetry");
  m.on_line(telemetry());
  CHECK(value(m, "state") == "grasp   grasped yes   command none");
  CHECK(value(m, "orientation φ") == "-14.88°");
  CHECK(value(m, "forces") == "pad 0 2.25 N   pad 2 1.98 N   grasp 2.11 N   squeeze 0.25 mm");
  CHECK(value(m, "S_F / S_G") == "yes / no");
  CHECK(tone(m, "S_F / S_G") == Tone::warning);  // held while the friction check fails
  CHECK(value(m, "joints 1 2 5 6") == "-10.00°  20.00°  5.00°  -2.50°");
  CHECK(value(m, "targets") == "-9.00°  21.00°  6.00°  -1.50°");
  CHECK(value(m, "faults") == "none");
  CHECK(tone(m, "faults") == Tone::good);
  CHECK(value(m, "links") == "joint up (reading 0.002 s old)   tactile bringup (frame 0.250 s old)");
  CHECK(tone(m, "links") == Tone::warning);
  CHECK(value(m, "last reply") == "watch: ok watch");
  CHECK(value(m, "last error") == "none");
}

TEST_CASE("latched faults are named and stand out", "[client][ui]") {
  UiModel m = watching();
  m.on_line(telemetry("none", "none", 0, "[\"hand_link_timeout\",\"bus_off\"]"));
  CHECK(value(m, "faults").starts_with("hand_link_timeout, bus_off"));
  CHECK(tone(m, "faults") == Tone::alert);
}

TEST_CASE("fields an older daemon does not send show as unknown", "[client][ui]") {
  UiModel m = watching();
  m.on_line("{\"tick\":1,\"state\":\"init\",\"orientation_deg\":0.000}");
  CHECK(value(m, "orientation φ") == "0.00°");
  CHECK(value(m, "faults") == "–");
  CHECK(tone(m, "faults") == Tone::normal);
  CHECK(value(m, "links") == "joint – (reading – old)   tactile – (frame – old)");
}

TEST_CASE("the last refusal stays until the next command, the last event stays", "[client][ui]") {
  UiModel m = watching();
  m.on_line(telemetry("friction", "turn_refused"));
  m.on_line(telemetry("none", "none"));
  CHECK(value(m, "refusal") == "friction at 12.50 s");
  CHECK(tone(m, "refusal") == Tone::warning);
  CHECK(value(m, "last event") == "turn_refused at 12.50 s");
  REQUIRE(m.on_action(Action::open));
  CHECK(value(m, "refusal") == "none");
  CHECK(value(m, "last event") == "turn_refused at 12.50 s");
}

TEST_CASE("an err reply is shown with its code name, a refusal also as the refusal", "[client][ui]") {
  UiModel m = watching();
  REQUIRE(m.on_action(Action::cw) == Request{Verb::cw, 1});
  m.on_line("err 6 not_grasped");
  CHECK(value(m, "last error") == "cw 1: err 6 refused: not_grasped");
  CHECK(tone(m, "last error") == Tone::alert);
  CHECK(value(m, "refusal") == "not_grasped");
  REQUIRE(m.on_action(Action::clear));
  m.on_line("err 7 bus_off");
  CHECK(value(m, "last error") == "clear: err 7 fault_persists: bus_off");
  CHECK(value(m, "refusal") == "none");
  REQUIRE(m.on_action(Action::stop));
  m.on_line("ok stop cancelled=2");
  CHECK(value(m, "last reply") == "stop: ok stop cancelled=2");
  CHECK(value(m, "last error") == "clear: err 7 fault_persists: bus_off");  // kept
}

TEST_CASE("the axes row says what the first close will do, and that it is under way", "[client][ui]") {
  UiModel m = watching();
  const auto with_axes = [](const std::string& axes, const std::string& after) {
    std::string line = telemetry();
    line.insert(line.size() - 1, ",\"axes\":\"" + axes + "\",\"after_axes\":\"" + after + "\"");
    return line;
  };
  m.on_line(with_axes("off", "none"));
  CHECK(value(m, "axes") ==
        "off: nothing moves until c (close) or o (open), which powers them and turns the base to the opposed posture first");
  CHECK(tone(m, "axes") == Tone::warning);
  // The close is answered at once; the base then turns for up to 4.5 s before it closes.
  REQUIRE(m.on_action(Action::close) == Request{Verb::close});
  m.on_line("ok close axes=powering");
  CHECK(value(m, "last reply") == "close: ok close axes=powering");
  CHECK(value(m, "last error") == "none");
  m.on_line(with_axes("powering", "close"));
  CHECK(value(m, "axes") == "powering, the base turning to the opposed posture; then close");
  m.on_line(with_axes("powering", "none"));  // a stop dropped the close: the turn under way finishes
  CHECK(value(m, "axes") == "powering, the base turning to the opposed posture");
  m.on_line(with_axes("ready", "none"));
  CHECK(value(m, "axes") == "powered, opposed");
  CHECK(tone(m, "axes") == Tone::good);
}

TEST_CASE("held turn keys send no more once a few steps wait", "[client][ui]") {
  UiModel m = watching();
  m.on_line(telemetry("none", "none", 2));
  REQUIRE(m.on_action(Action::ccw) == Request{Verb::ccw, 1});  // 2 queued + 0 unanswered
  CHECK_FALSE(m.on_action(Action::ccw));                       // 2 queued + 1 unanswered
  CHECK_FALSE(m.on_action(Action::cw));
  CHECK(m.skipped_turn_keys() == 2);
  CHECK(value(m, "queued").find("2 turn key(s) not sent") != std::string::npos);
  // Other keys always go through.
  CHECK(m.on_action(Action::stop) == Request{Verb::stop});
  m.on_line("ok ccw 1 queued=3");
  CHECK(value(m, "queued").starts_with("3 turn step(s)"));
  CHECK_FALSE(m.on_action(Action::cw));
  m.on_line("ok stop cancelled=3");
  m.on_line(telemetry("none", "none", 0));
  CHECK(m.on_action(Action::cw) == Request{Verb::cw, 1});
}

TEST_CASE("unreachable and lost connections are shown, keys are not sent then", "[client][ui]") {
  UiModel m("/run/test.sock");
  m.on_unreachable("cannot connect: No such file or directory");
  m.on_unreachable("cannot connect: No such file or directory");
  CHECK(value(m, "daemon") ==
        "daemon not reachable, retrying (attempt 2): cannot connect: No such file or directory");
  CHECK(tone(m, "daemon") == Tone::alert);
  CHECK_FALSE(m.on_action(Action::close));
  CHECK(value(m, "last error") == "close not sent: the daemon is not reachable");

  m.on_connected();
  m.on_line("ok watch");
  m.on_line(telemetry());
  REQUIRE(m.on_action(Action::close));
  m.on_disconnected("the daemon closed the connection");
  CHECK_FALSE(m.connected());
  CHECK(value(m, "daemon") == "connection lost: the daemon closed the connection");
  CHECK(value(m, "orientation φ") == "–");  // no longer current
  CHECK(value(m, "last error") == "1 command(s) got no reply: the connection was lost");
  // The next connection starts in step: its first reply is for its own watch.
  m.on_connected();
  m.on_line("ok watch");
  CHECK(value(m, "last reply") == "watch: ok watch");
  CHECK(value(m, "daemon") == "connected to /run/test.sock");
}

TEST_CASE("bad lines and out-of-step replies are reported, the view keeps the last good record",
          "[client][ui]") {
  UiModel m = watching();
  m.on_line(telemetry());
  m.on_line("{\"tick\":\"x\"}");
  CHECK(m.bad_telemetry_lines() == 1);
  CHECK(value(m, "last error") ==
        "telemetry line skipped (field 'tick': expected a count (an integer of 0 or more))");
  CHECK(value(m, "orientation φ") == "-14.88°");
  REQUIRE(m.on_action(Action::open));
  m.on_line("ok close");
  CHECK(value(m, "last error") == "reply 'ok close' does not answer 'open'");
  m.on_line("ok open");
  CHECK(value(m, "last error") == "a reply to no command: 'ok open'");
}

TEST_CASE("the view knows when it needs redrawing", "[client][ui]") {
  UiModel m = watching();
  CHECK(m.changed());
  m.mark_drawn();
  CHECK_FALSE(m.changed());
  m.on_line(telemetry());
  CHECK(m.changed());
}
