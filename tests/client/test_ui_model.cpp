// SPDX-License-Identifier: Apache-2.0
// What the interactive view shows from telemetry and replies, and which keys it sends.
#include "ui_model.hpp"

#include <catch2/catch.hpp>

#include <cstdio>
#include <string>
#include <vector>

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
         "020}";
}

/// The daemon's `status --json` reply, with its limits; the watch record's fields left out.
const std::string kStatusJson =
    "ok {\"tick\":1,\"loop\":{\"rate_hz\":100.0},\"limits\":{\"turn_step_deg\":0.25,\"friction_coefficient\":0.4,"
    "\"max_squeeze_mm\":6,\"max_grip_force_n\":8,\"max_input_age_s\":0.5,\"max_queued_steps\":50},"
    "\"resumed_grasp\":false}";

/// A model connected and subscribed, at `now_s` on the client's clock.
UiModel watching(const std::string& status_reply = kStatusJson, double now_s = 100.0) {
  UiModel m("/run/test.sock");
  m.set_time(now_s);
  CHECK(m.on_connected() == std::vector<Request>{Request{Verb::status, 1, true}, Request{Verb::watch}});
  m.on_line(status_reply);
  m.on_line("ok watch");
  return m;
}

/// `line` with `fields` (",\"name\":value…") added before its closing brace.
std::string with(std::string line, const std::string& fields) {
  line.insert(line.size() - 1, fields);
  return line;
}

}  // namespace

TEST_CASE("the estimate shows its uncertainty, and says when it is no longer trusted", "[client][ui]") {
  UiModel m = watching();
  m.on_line(with(telemetry(), ",\"orientation_uncertainty_deg\":0.420,\"orientation_trusted\":true"));
  CHECK(value(m, "orientation φ") == "-14.88° ± 0.4°");
  CHECK(tone(m, "orientation φ") == Tone::normal);
  m.on_line(with(telemetry(), ",\"orientation_uncertainty_deg\":2.600,\"orientation_trusted\":false"));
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
  CHECK(value(m, "forces") == "pads 0 / 2 2.25 / 1.98 N  grasp 2.11 N  squeeze 0.25 mm");
  CHECK(value(m, "S_F / S_G") == "yes / no");
  CHECK(tone(m, "S_F / S_G") == Tone::warning);  // held while the friction check fails
  CHECK(value(m, "joints 1 2 5 6") == "-10.00°  20.00°  5.00°  -2.50°");
  CHECK(value(m, "targets") == "-9.00°  21.00°  6.00°  -1.50°");
  CHECK(value(m, "faults") == "none");
  CHECK(tone(m, "faults") == Tone::good);
  CHECK(value(m, "links") == "joint up 0.002 s   tactile bringup 0.020 s");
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
  CHECK(value(m, "links") == "joint – –   tactile – –");
  CHECK(value(m, "force band") == "–");
}

TEST_CASE("the last refusal stays until the next command, the last event stays", "[client][ui]") {
  UiModel m = watching();
  m.on_line(telemetry("friction", "turn_refused"));
  m.on_line(telemetry("none", "none"));
  CHECK(value(m, "refusal") == "limit: friction cone at 12.50 s");
  CHECK(tone(m, "refusal") == Tone::warning);
  CHECK(value(m, "last event") == "turn_refused at 12.50 s");
  REQUIRE(m.on_action(Action::open));
  CHECK(value(m, "refusal") == "none");
  CHECK(value(m, "last event") == "turn_refused at 12.50 s");
}

TEST_CASE("an err reply is shown with its code name, a refusal as the refusal and no error", "[client][ui]") {
  UiModel m = watching();
  REQUIRE(m.on_action(Action::cw) == Request{Verb::cw, 1});
  m.on_line("err 6 cw 1 refused: not_grasped");
  CHECK(value(m, "refusal") == "refused: nothing grasped");
  CHECK(value(m, "last reply") == "cw 1: refused: nothing grasped");
  CHECK(value(m, "last error") == "none");
  REQUIRE(m.on_action(Action::ccw));
  m.on_line("err 6 ccw 1 refused: joint_limit");
  CHECK(value(m, "refusal") == "limit: joint range");
  CHECK(tone(m, "refusal") == Tone::warning);
  CHECK(value(m, "last reply") == "ccw 1: limit: joint range");
  REQUIRE(m.on_action(Action::close));
  m.on_line("err 5 queue full");
  CHECK(value(m, "last error") == "close: err 5 queue_full: queue full");
  CHECK(tone(m, "last error") == Tone::alert);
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
  CHECK(value(m, "axes") == "off: c or o powers them and turns the base to opposed first");
  CHECK(tone(m, "axes") == Tone::warning);
  // The close is answered at once; the base then turns for up to 4.5 s before it closes.
  REQUIRE(m.on_action(Action::close) == Request{Verb::close});
  m.on_line("ok close axes=powering");
  CHECK(value(m, "last reply") == "close: ok close axes=powering");
  CHECK(value(m, "last error") == "none");
  m.on_line(with_axes("powering", "close"));
  CHECK(value(m, "axes") == "powering, the base turning to opposed; then close");
  m.on_line(with_axes("powering", "none"));  // a stop dropped the close: the turn under way finishes
  CHECK(value(m, "axes") == "powering, the base turning to opposed");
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
  CHECK(value(m, "queued") == "2 turn step(s) of 50   (2 key(s) not sent while 3 waited)");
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
  CHECK(value(m, "daemon") == "daemon not reachable, retrying (attempt 2): cannot connect: No such file or directory");
  CHECK(tone(m, "daemon") == Tone::alert);
  CHECK_FALSE(m.on_action(Action::close));
  CHECK(value(m, "last error") == "close not sent: the daemon is not reachable");

  m.on_connected();
  m.on_line(kStatusJson);
  m.on_line("ok watch");
  m.on_line(telemetry());
  REQUIRE(m.on_action(Action::close));
  m.on_disconnected("the daemon closed the connection");
  CHECK_FALSE(m.connected());
  CHECK(value(m, "daemon") == "connection lost: the daemon closed the connection");
  CHECK(value(m, "orientation φ") == "–");  // no longer current
  CHECK(value(m, "last error") == "1 command(s) got no reply: the connection was lost");
  // The next connection starts in step: its first replies are for its own status and watch.
  m.on_connected();
  m.on_line(kStatusJson);
  m.on_line("ok watch");
  CHECK(value(m, "last reply") == "watch: ok watch");
  CHECK(value(m, "daemon") == "connected to /run/test.sock");
}

TEST_CASE("bad lines and out-of-step replies are reported, the view keeps the last good record", "[client][ui]") {
  UiModel m = watching();
  m.on_line(telemetry());
  m.on_line("{\"tick\":\"x\"}");
  CHECK(m.bad_telemetry_lines() == 1);
  CHECK(value(m, "last error") == "telemetry line skipped (field 'tick': expected a count (an integer of 0 or more))");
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

namespace {

struct Held {
  double phi_deg = -14.88;
  double along_mm = 12.0;  ///< the first pad's contact; the second's is 20 mm
  double joint1_deg = -10.0;
  std::string faults = "[]";
  int tick = 42;
  double time_s = 12.5;
  bool grasped = true;
  std::string state = "grasp";
  double uncertainty_deg = 0.4;
};

/// A record of a grasp as the daemon sends it, with what the orientation view compares.
std::string held(const Held& h) {
  char line[640];
  std::snprintf(line, sizeof line,
                "{\"tick\":%d,\"time_s\":%.3f,\"state\":\"%s\",\"grasped\":%s,\"orientation_deg\":%.3f,"
                "\"orientation_uncertainty_deg\":%.3f,\"orientation_trusted\":true,\"contact_along_mm\":[%.3f,20.000],"
                "\"joints_deg\":[%.3f,20.000,5.000,-2.500],\"faults\":%s,\"joint_link\":\"up\",\"tactile_link\":\"up\","
                "\"joints_age_s\":0.002,\"tactile_age_s\":0.020}",
                h.tick, h.time_s, h.state.c_str(), h.grasped ? "true" : "false", h.phi_deg, h.uncertainty_deg,
                h.along_mm, h.joint1_deg, h.faults.c_str());
  return line;
}

}  // namespace

TEST_CASE("φ carries on across a clear that takes over the same grasp", "[client][ui][orientation]") {
  UiModel m = watching();
  m.on_line(held({.phi_deg = -14.88}));
  m.on_line(held({.phi_deg = -14.88, .faults = "[\"tactile_stale\"]", .tick = 43}));
  // The clear's new core takes the grasp over at φ = 0, its contacts where they were.
  m.on_line(held({.phi_deg = 0.0, .along_mm = 12.3, .tick = 44, .uncertainty_deg = 0.0}));
  CHECK(value(m, "orientation φ") == "-14.88° ± 0.4°  carried over the clear");
  CHECK(tone(m, "orientation φ") == Tone::normal);
  // Turned on from there: the new core's φ and uncertainty add to what was carried.
  m.on_line(held({.phi_deg = 0.25, .tick = 45, .uncertainty_deg = 0.1}));
  CHECK(value(m, "orientation φ") == "-14.63° ± 0.5°  carried over the clear");
  // Opened: the next grasp has its own reference.
  m.on_line(held({.phi_deg = 0.25, .tick = 46, .grasped = false, .state = "open"}));
  m.on_line(held({.phi_deg = 0.0, .tick = 47}));
  CHECK(value(m, "orientation φ") == "0.00° ± 0.4°");
}

TEST_CASE("φ says it restarted when the grasp taken over at a clear is not the one held", "[client][ui][orientation]") {
  UiModel m = watching();
  m.on_line(held({.phi_deg = -14.88}));
  m.on_line(held({.phi_deg = -14.88, .faults = "[\"hand_link_timeout\"]", .tick = 43}));
  m.on_line(held({.phi_deg = 0.0, .along_mm = 14.0, .tick = 44, .uncertainty_deg = 0.0}));  // slid 2 mm
  CHECK(value(m, "orientation φ") == "0.00° ± 0.0°  restarted at 0: grasp moved at the clear");
  CHECK(tone(m, "orientation φ") == Tone::warning);

  // Fingers that moved while the contacts stayed put are no same grasp either.
  UiModel n = watching();
  n.on_line(held({.phi_deg = 3.0}));
  n.on_line(held({.phi_deg = 3.0, .faults = "[\"joint_limit\"]", .tick = 43}));
  n.on_line(held({.phi_deg = 0.0, .joint1_deg = -9.0, .tick = 44}));
  CHECK(value(n, "orientation φ").ends_with("restarted at 0: grasp moved at the clear"));
}

TEST_CASE("φ across a daemon restart: carried when the grasp is found unchanged, else restarted",
          "[client][ui][orientation]") {
  UiModel m = watching();
  m.on_line(held({.phi_deg = 7.5, .tick = 900, .time_s = 9.0}));
  m.on_disconnected("the daemon closed the connection");
  m.on_connected();
  m.on_line(kStatusJson);
  m.on_line("ok watch");
  // The new daemon counts from its own start; its links come up before it finds the grasp.
  m.on_line(held({.phi_deg = 0.0, .tick = 3, .time_s = 0.03, .grasped = false, .state = "init"}));
  CHECK(value(m, "orientation φ") == "0.00°  daemon restarted: grasp not yet taken over");
  m.on_line(held({.phi_deg = 0.0, .tick = 4, .time_s = 0.04, .uncertainty_deg = 0.0}));
  CHECK(value(m, "orientation φ") == "7.50° ± 0.4°  carried over a daemon restart");

  UiModel n = watching();
  n.on_line(held({.phi_deg = 7.5, .tick = 900, .time_s = 9.0}));
  n.on_disconnected("the daemon closed the connection");
  n.on_connected();
  n.on_line(kStatusJson);
  n.on_line("ok watch");
  n.on_line(held({.phi_deg = 0.0, .along_mm = 16.0, .tick = 4, .time_s = 0.04}));
  CHECK(value(n, "orientation φ").ends_with("restarted at 0: grasp moved at the restart"));
  CHECK(tone(n, "orientation φ") == Tone::warning);

  // A restarted daemon that found no grasp, then a close: a new grasp, whatever its contacts.
  UiModel c = watching();
  c.on_line(held({.phi_deg = 7.5, .tick = 900, .time_s = 9.0}));
  c.on_disconnected("the daemon closed the connection");
  c.on_connected();
  c.on_line(kStatusJson);
  c.on_line("ok watch");
  c.on_line(held({.phi_deg = 0.0, .tick = 3, .time_s = 0.03, .grasped = false, .state = "init"}));
  c.on_line(held({.phi_deg = 0.0, .tick = 4, .time_s = 0.04, .grasped = false, .state = "close"}));
  c.on_line(held({.phi_deg = 0.0, .tick = 5, .time_s = 0.05}));
  CHECK(value(c, "orientation φ") == "0.00° ± 0.4°");

  // The same daemon after a lost connection: its φ simply goes on.
  UiModel k = watching();
  k.on_line(held({.phi_deg = 7.5, .tick = 900, .time_s = 9.0}));
  k.on_disconnected("the daemon closed the connection");
  k.on_connected();
  k.on_line(kStatusJson);
  k.on_line("ok watch");
  k.on_line(held({.phi_deg = 7.5, .tick = 950, .time_s = 9.5}));
  CHECK(value(k, "orientation φ") == "7.50° ± 0.4°");
}

TEST_CASE("a link whose data is old shows stale with its age, and the values it feeds are marked",
          "[client][ui][stale]") {
  UiModel m = watching();  // the daemon's max_input_age_s: 0.5 s
  m.on_line(with(telemetry(), ",\"force_band_n\":[1.5,4.5]"));
  CHECK(value(m, "links") == "joint up 0.002 s   tactile bringup 0.020 s");
  CHECK(value(m, "forces").find("stale") == std::string::npos);
  // No line for 0.6 s: the readings the view shows have aged with it.
  m.mark_drawn();
  m.set_time(100.6);
  CHECK(m.changed());  // the ages count on
  CHECK(value(m, "links") == "joint stale 0.6 s   tactile stale 0.6 s");
  CHECK(tone(m, "links") == Tone::warning);
  CHECK(value(m, "joints 1 2 5 6") == "-10.00°  20.00°  5.00°  -2.50°  stale");
  CHECK(tone(m, "joints 1 2 5 6") == Tone::warning);
  CHECK(value(m, "forces").ends_with("squeeze 0.25 mm  stale"));
  CHECK(value(m, "force band") == "1.50–4.50 N  stale");
  CHECK(value(m, "S_F / S_G") == "yes / no  stale");
  CHECK(value(m, "orientation φ") == "-14.88°  stale");
  CHECK(value(m, "targets").find("stale") == std::string::npos);  // commanded, not read

  // The daemon reports a stale tactile link itself: only what the pads feed is marked.
  std::string line = telemetry();
  line.replace(line.find("\"tactile_age_s\":0.020"), 21, "\"tactile_age_s\":1.260");
  m.on_line(line);
  CHECK(value(m, "links") == "joint up 0.002 s   tactile stale 1.3 s");
  CHECK(value(m, "joints 1 2 5 6").find("stale") == std::string::npos);
  CHECK(value(m, "S_F / S_G").ends_with("stale"));
}

TEST_CASE("without the daemon's limits a reading is stale at the shipped max_input_age_s", "[client][ui][stale]") {
  UiModel m = watching("ok {\"tick\":1}");  // an older daemon: no limits
  CHECK(value(m, "limits") == "–");
  m.on_line(telemetry());
  m.set_time(100.0 + kDefaultStaleAfter_s - 0.01);
  CHECK(value(m, "links").starts_with("joint up"));
  m.set_time(100.0 + kDefaultStaleAfter_s + 0.01);
  CHECK(value(m, "links").starts_with("joint stale"));
}

TEST_CASE("the force band and the configured limits are shown", "[client][ui]") {
  UiModel m = watching();
  CHECK(value(m, "limits") == "Δφ 0.25°/step  μ 0.40  squeeze ≤ 6.0 mm  grip ≤ 8.0 N");
  m.on_line(with(telemetry(), ",\"force_band_n\":[1.5,4.5],\"grip_raise_n\":0.0"));
  CHECK(value(m, "force band") == "1.50–4.50 N");
  CHECK(tone(m, "force band") == Tone::normal);
  // Raised by slips, and the grasp force (2.11 N) below it: both worth saying.
  m.on_line(with(telemetry(), ",\"force_band_n\":[2.5,5.5],\"grip_raise_n\":1.0"));
  CHECK(value(m, "force band") == "2.50–5.50 N  raised 1.00 N by slips  force outside");
  CHECK(tone(m, "force band") == Tone::warning);
  // The status --json reply is read for its limits, not shown as a reply.
  CHECK(value(m, "last reply") == "watch: ok watch");
}

TEST_CASE("replies and errors expire, and the view redraws when they do", "[client][ui]") {
  UiModel m = watching();
  REQUIRE(m.on_action(Action::clear));
  m.on_line("err 7 bus_off");
  CHECK(value(m, "last reply") == "clear: err 7");
  CHECK(value(m, "last error") == "clear: err 7 fault_persists: bus_off");
  m.mark_drawn();
  m.set_time(100.0 + kReplyShown_s - 0.1);
  CHECK_FALSE(m.changed());
  CHECK(value(m, "last reply") == "clear: err 7");
  m.set_time(100.0 + kReplyShown_s);
  CHECK(m.changed());
  CHECK(value(m, "last reply") == "none");
  CHECK(value(m, "last error") == "clear: err 7 fault_persists: bus_off");
  m.mark_drawn();
  m.set_time(100.0 + kErrorShown_s);
  CHECK(m.changed());
  CHECK(value(m, "last error") == "none");
  CHECK(tone(m, "last error") == Tone::normal);
}

TEST_CASE("every row of a busy view fits 63 columns, the width beside the labels at 80", "[client][ui]") {
  UiModel m = watching();
  std::string line = with(telemetry("friction", "turn_refused", 49),
                          ",\"force_band_n\":[12.5,15.5],\"grip_raise_n\":10.0,\"orientation_uncertainty_deg\":12.400,"
                          "\"orientation_trusted\":false,\"axes\":\"powering\",\"after_axes\":\"close\"");
  line.replace(line.find("\"tactile_age_s\":0.020"), 21, "\"tactile_age_s\":10.250");
  m.on_line(line);
  for (const ViewRow& r : m.rows()) {
    std::size_t columns = 0;
    for (const char c : r.value) columns += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
    INFO(r.label << ": " << r.value);
    // A long error or connection message wraps; nothing the telemetry fills does.
    if (r.label != "last error" && r.label != "daemon") CHECK(columns <= 63);
  }
}
