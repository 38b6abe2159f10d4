// SPDX-License-Identifier: Apache-2.0
// sdh-teleop's one-shot commands end to end: the program run against the scripted fake daemon,
// checking the exact requests, what is printed, the exit statuses and the record CSV.
#include "client_process.hpp"
#include "fake_daemon.hpp"

#include <catch2/catch.hpp>

#include <signal.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace sdh::client::test;
using Script = FakeDaemon::Script;

namespace {

std::string telemetry_line(int tick, double time_s) {
  std::ostringstream s;
  s << "{\"tick\":" << tick << ",\"time_s\":" << time_s
    << ",\"state\":\"grasp\",\"command\":\"none\",\"event\":\"none\",\"refusal\":\"none\",\"grasped\":true,"
       "\"orientation_deg\":-1.250,\"contact_segment_deg\":-0.750,\"pad_force_n\":[2.000,2.100],\"grasp_force_n\":2."
       "050,\"s_f\":true,"
       "\"s_g\":true,\"s_g_turn\":null,\"joints_deg\":[-10.000,20.000,5.000,-2.500],\"targets_deg\":[-10.000,20.000,5."
       "000,-2."
       "500],"
       "\"squeeze_mm\":0.100,\"queued_steps\":0,\"faults\":[],\"joint_link\":\"up\",\"tactile_link\":\"up\","
       "\"joints_age_s\":0.001,\"tactile_age_s\":0.020}\n";
  return s.str();
}

/// "2026-03-14T09:26:53.589" (UTC) as seconds since 1970, or NaN when it is not that form.
double seconds_since_epoch(const std::string& utc) {
  std::tm t{};
  int millis = -1;
  if (std::sscanf(utc.c_str(), "%4d-%2d-%2dT%2d:%2d:%2d.%3d", &t.tm_year, &t.tm_mon, &t.tm_mday, &t.tm_hour, &t.tm_min,
                  &t.tm_sec, &millis) != 7) {
    return std::nan("");
  }
  t.tm_year -= 1900;
  t.tm_mon -= 1;
  return static_cast<double>(timegm(&t)) + millis / 1000.0;
}

std::size_t count_lines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream s(text);
  for (std::string line; std::getline(s, line);) lines.push_back(line);
  return lines;
}

/// Runs sdh-teleop against `daemon` and waits for the daemon's script to end too.
ClientProcess::Result run_against(FakeDaemon& daemon, std::vector<std::string> args) {
  args.insert(args.begin(), {"--socket", daemon.socket_path()});
  ClientProcess::Result r = run_client(args);
  daemon.join();
  INFO("stderr: " << r.err);
  CHECK_FALSE(r.timed_out);
  CHECK(daemon.problems() == std::vector<std::string>{});
  return r;
}

}  // namespace

TEST_CASE("a command is sent as one line and its ok reply printed", "[client][e2e]") {
  FakeDaemon daemon(Script().expect("close").send("ok close\n").wait_for_hang_up());
  const auto r = run_against(daemon, {"close"});
  CHECK(r.exit_status == 0);
  CHECK(r.out == "close\n");
  CHECK(r.err.empty());
  CHECK(daemon.requests() == std::vector<std::string>{"close"});
}

TEST_CASE("turn commands carry their step count", "[client][e2e]") {
  FakeDaemon three(Script().expect("cw 3").send("ok cw 3 queued=3\n").wait_for_hang_up());
  auto r = run_against(three, {"cw", "3"});
  CHECK(r.exit_status == 0);
  CHECK(r.out == "cw 3 queued=3\n");

  FakeDaemon one(Script().expect("ccw 1").send("ok ccw 1 queued=4\n").wait_for_hang_up());
  r = run_against(one, {"ccw"});
  CHECK(r.exit_status == 0);
  CHECK(r.out == "ccw 1 queued=4\n");
}

TEST_CASE("status, status --json, stop, clear, help and open", "[client][e2e]") {
  struct Case {
    std::vector<std::string> args;
    std::string request;
    std::string reply;
  };
  for (const Case& c :
       std::vector<Case>{{{"status"},
                          "status",
                          "state=grasp grasped=true phi_deg=-1.250 force_n=2.00,2.10 faults=none links=up,up queued=0"},
                         {{"status", "--json"}, "status --json", "{\"tick\":5,\"loop\":{\"rate_hz\":1000}}"},
                         {{"stop"}, "stop", "stop cancelled=4"},
                         {{"clear"}, "clear", "clear"},
                         {{"open"}, "open", "open"},
                         {{"help"}, "help", "close open cw [n] ccw [n] stop status [--json] watch clear help"}}) {
    INFO(c.request);
    FakeDaemon daemon(Script().expect(c.request).send("ok " + c.reply + "\n").wait_for_hang_up());
    const auto r = run_against(daemon, c.args);
    CHECK(r.exit_status == 0);
    CHECK(r.out == c.reply + "\n");
  }
}

TEST_CASE("a reply in pieces and with CRLF is one reply", "[client][e2e]") {
  FakeDaemon daemon(Script().expect("close").send("ok cl").send("ose\r\n").wait_for_hang_up());
  const auto r = run_against(daemon, {"close"});
  CHECK(r.exit_status == 0);
  CHECK(r.out == "close\n");
}

TEST_CASE("an err reply exits 1 with the daemon's message on stderr", "[client][e2e]") {
  FakeDaemon refused(Script().expect("close").send("err 6 already_grasped\n").wait_for_hang_up());
  auto r = run_against(refused, {"close"});
  CHECK(r.exit_status == 1);
  CHECK(r.out.empty());
  CHECK(r.err == "sdh-teleop: close: err 6 refused: already_grasped\n");

  FakeDaemon full(Script().expect("ccw 60").send("err 5 60 steps would make 70 wait, at most 50\n").wait_for_hang_up());
  r = run_against(full, {"ccw", "60"});
  CHECK(r.exit_status == 1);
  CHECK(r.err == "sdh-teleop: ccw 60: err 5 queue_full: 60 steps would make 70 wait, at most 50\n");
}

TEST_CASE("no daemon at the socket exits 3 naming the path, the reason and where to look", "[client][e2e]") {
  const std::string directory = make_temporary_directory();
  const std::string missing = directory + "/command.sock";
  auto r = run_client({"--socket", missing, "close"});
  CHECK(r.exit_status == 3);
  CHECK(r.err.find(missing) != std::string::npos);
  CHECK(r.err.find("No such file or directory") != std::string::npos);
  CHECK(r.err.find("systemctl status sdh-teleopd") != std::string::npos);
  remove_temporary_directory(directory);

  RefusingSocket refusing;
  r = run_client({"status", "--socket", refusing.socket_path()});
  CHECK(r.exit_status == 3);
  CHECK(r.err.find(refusing.socket_path()) != std::string::npos);
  CHECK(r.err.find("Connection refused") != std::string::npos);
}

TEST_CASE("SDH_TELEOP_SOCKET names the socket when --socket does not", "[client][e2e]") {
  FakeDaemon daemon(Script().expect("stop").send("ok stop cancelled=0\n").wait_for_hang_up());
  const auto r = run_client({"stop"}, {"SDH_TELEOP_SOCKET=" + daemon.socket_path()});
  daemon.join();
  CHECK(r.exit_status == 0);
  CHECK(daemon.requests() == std::vector<std::string>{"stop"});
}

TEST_CASE("a connection lost before the reply exits 4", "[client][e2e]") {
  FakeDaemon daemon(Script().expect("open").hang_up());
  const auto r = run_against(daemon, {"open"});
  CHECK(r.exit_status == 4);
  CHECK(r.err == "sdh-teleop: the daemon closed the connection before replying to 'open'\n");
}

TEST_CASE("a reply that does not answer the command, or is not in the protocol, exits 5", "[client][e2e]") {
  FakeDaemon wrong(Script().expect("close").send("ok open\n").wait_for_hang_up());
  auto r = run_against(wrong, {"close"});
  CHECK(r.exit_status == 5);
  CHECK(r.err == "sdh-teleop: the daemon's reply 'ok open' does not answer 'close'\n");

  FakeDaemon garbage(Script().expect("clear").send("banana\n").wait_for_hang_up());
  r = run_against(garbage, {"clear"});
  CHECK(r.exit_status == 5);
  CHECK(r.err == "sdh-teleop: the daemon's reply 'banana' does not answer 'clear'\n");
}

TEST_CASE("no reply within --timeout exits 5", "[client][e2e]") {
  FakeDaemon daemon(Script().expect("stop").wait_for_hang_up());
  const auto r = run_against(daemon, {"--timeout", "0.2", "stop"});
  CHECK(r.exit_status == 5);
  CHECK(r.err == "sdh-teleop: no reply from the daemon to 'stop' within 0.2 s\n");
}

TEST_CASE("usage errors exit 2 before connecting, --help exits 0", "[client][e2e]") {
  auto r = run_client({"--socket", "/nonexistent/sock", "cw", "0"});
  CHECK(r.exit_status == 2);
  CHECK(r.err.starts_with("sdh-teleop: "));
  CHECK(r.err.find("No such file") == std::string::npos);
  r = run_client({"--help"});
  CHECK(r.exit_status == 0);
  CHECK(r.out.find("Exit statuses") != std::string::npos);
  // The interactive view needs a terminal; the test's stdin is /dev/null.
  r = run_client({"--socket", "/nonexistent/sock"});
  CHECK(r.exit_status == 2);
  CHECK(r.err.find("needs a terminal") != std::string::npos);
}

TEST_CASE("watch prints the telemetry lines and exits 4 when the daemon goes away", "[client][e2e]") {
  const std::string lines = telemetry_line(1, 0.001) + telemetry_line(2, 0.002) + telemetry_line(3, 0.003);
  FakeDaemon daemon(Script().expect("watch").send("ok watch\n" + lines).hang_up());
  const auto r = run_against(daemon, {"watch"});
  CHECK(r.exit_status == 4);
  CHECK(r.out == lines);
  CHECK(r.err == "sdh-teleop: the daemon closed the connection\n");
}

TEST_CASE("watch stops cleanly on SIGINT and SIGTERM", "[client][e2e]") {
  for (const int signal_number : {SIGINT, SIGTERM}) {
    FakeDaemon daemon(Script()
                          .expect("watch")
                          .send("ok watch\n" + telemetry_line(1, 0.001))
                          .send("ok stray reply\n" + telemetry_line(2, 0.002))
                          .wait_for_hang_up());
    ClientProcess client({"--socket", daemon.socket_path(), "watch"});
    REQUIRE(client.wait_for_stdout([](const std::string& out) { return count_lines(out) >= 2; }));
    client.send_signal(signal_number);
    const auto r = client.finish();
    daemon.join();
    CHECK(r.exit_status == 0);
    CHECK(r.out == telemetry_line(1, 0.001) + telemetry_line(2, 0.002));
    CHECK(r.err == "sdh-teleop: ignored a reply to no command: 'ok stray reply'\n");
    CHECK(daemon.problems() == std::vector<std::string>{});
  }
}

TEST_CASE("record writes a header and one row per line for --seconds of daemon time", "[client][e2e]") {
  const std::string directory = make_temporary_directory();
  const std::string csv = directory + "/session.csv";
  FakeDaemon daemon(Script()
                        .expect("watch")
                        .send("ok watch\n" + telemetry_line(1, 10.0) + telemetry_line(2, 10.1))
                        .send(telemetry_line(3, 10.2) + telemetry_line(4, 10.3) + telemetry_line(5, 10.4))
                        .wait_for_hang_up());
  const auto r = run_against(daemon, {"record", csv, "--seconds", "0.25"});
  CHECK(r.exit_status == 0);
  CHECK(r.out.empty());
  CHECK(r.err == "sdh-teleop: recorded 3 row(s) in " + csv + "\n");
  const std::vector<std::string> rows = lines_of(read_file(csv));
  REQUIRE(rows.size() == 4);
  CHECK(rows[0].starts_with("wall_time_utc,tick,time_s,state,"));
  CHECK(rows[0].find("joint_axis1_deg,joint_axis2_deg,joint_axis5_deg,joint_axis6_deg") != std::string::npos);
  // The wall clock is the client's: UTC, to the millisecond, at the time of this run.
  REQUIRE(rows[1].size() > 25);
  CHECK(rows[1].substr(23, 2) == "Z,");
  CHECK(std::abs(seconds_since_epoch(rows[1].substr(0, 23)) - static_cast<double>(std::time(nullptr))) < 60.0);
  CHECK(
      rows[1].substr(25) ==
      "1,10,grasp,none,none,none,1,-1.25,-0.75,2,2.1,2.05,1,1,,-10,20,5,-2.5,-10,20,5,-2.5,0.1,0,,up,up,0.001,0.02"
      ",,,,,,,,,");  // the fake daemon's lines carry no contacts along the pads, slip, grip raise, band or uncertainty
  CHECK(rows[3].substr(25).starts_with("3,10.2,"));
  remove_temporary_directory(directory);
}

TEST_CASE("a killed recording keeps every row received", "[client][e2e]") {
  const std::string directory = make_temporary_directory();
  const std::string csv = directory + "/killed.csv";
  FakeDaemon daemon(
      Script().expect("watch").send("ok watch\n" + telemetry_line(1, 0.5) + telemetry_line(2, 0.6)).wait_for_hang_up());
  ClientProcess client({"--socket", daemon.socket_path(), "record", csv});
  REQUIRE(wait_until([&] { return count_lines(read_file(csv)) == 3; }));
  client.send_signal(SIGKILL);
  const auto r = client.finish();
  daemon.join();
  CHECK(r.signal == SIGKILL);
  const std::vector<std::string> rows = lines_of(read_file(csv));
  REQUIRE(rows.size() == 3);
  CHECK(rows[1].substr(25).starts_with("1,0.5,grasp,"));
  CHECK(rows[2].substr(25).starts_with("2,0.6,grasp,"));
  remove_temporary_directory(directory);
}

TEST_CASE("record skips bad lines with a message and keeps going, a lost daemon exits 4", "[client][e2e]") {
  const std::string directory = make_temporary_directory();
  const std::string csv = directory + "/bad.csv";
  FakeDaemon daemon(
      Script()
          .expect("watch")
          .send("ok watch\n" + telemetry_line(1, 1.0) + "{\"tick\":\"two\"}\n{not json\n" + telemetry_line(4, 1.3))
          .hang_up());
  const auto r = run_against(daemon, {"record", csv});
  CHECK(r.exit_status == 4);
  CHECK(r.err.find("telemetry line skipped (field 'tick': expected a count") != std::string::npos);
  CHECK(r.err.find("telemetry line skipped (not JSON): '{not json'") != std::string::npos);
  CHECK(r.err.find("the daemon closed the connection") != std::string::npos);
  CHECK(r.err.find("recorded 2 row(s) in " + csv + "; skipped 2 bad telemetry line(s)") != std::string::npos);
  const std::vector<std::string> rows = lines_of(read_file(csv));
  REQUIRE(rows.size() == 3);
  CHECK(rows[2].substr(25).starts_with("4,1.3,"));
  remove_temporary_directory(directory);
}

TEST_CASE("record to a file that cannot be written exits 6", "[client][e2e]") {
  FakeDaemon daemon(Script().expect("watch").send("ok watch\n" + telemetry_line(1, 1.0)).wait_for_hang_up());
  const auto r = run_against(daemon, {"record", "/nonexistent-directory/out.csv"});
  CHECK(r.exit_status == 6);
  CHECK(r.err == "sdh-teleop: cannot write /nonexistent-directory/out.csv: No such file or directory\n");
}

TEST_CASE("record answered err exits 1 and writes no file", "[client][e2e]") {
  const std::string directory = make_temporary_directory();
  const std::string csv = directory + "/none.csv";
  FakeDaemon daemon(Script().expect("watch").send("err 9 busy\n").wait_for_hang_up());
  const auto r = run_against(daemon, {"record", csv});
  CHECK(r.exit_status == 1);
  CHECK(r.err == "sdh-teleop: watch: err 9 busy: busy\n");
  CHECK_FALSE(std::ifstream(csv).good());
  remove_temporary_directory(directory);
}

namespace {

/// The daemon at rest with finger 0's pad under a weight, as `watch` sends it.
std::string resting_line(int tick, double time_s, double force_n, const char* scale = "[1.000,1.000]") {
  std::ostringstream s;
  s << "{\"tick\":" << tick << ",\"time_s\":" << time_s
    << ",\"state\":\"init\",\"command\":\"none\",\"event\":\"none\",\"refusal\":\"none\",\"grasped\":false,"
       "\"pad_force_n\":["
    << force_n << ",0.000],\"pad_scale\":" << scale
    << ",\"pad_saturated\":[0,0],\"faults\":[],\"joint_link\":\"up\",\"tactile_link\":\"up\"}\n";
  return s.str();
}

}  // namespace

TEST_CASE("calibrate averages the pad over its seconds, prints the scale and the line to write", "[client][e2e]") {
  std::string lines;
  for (int i = 0; i <= 100; ++i) lines += resting_line(i, 20.0 + 0.01 * i, i % 2 ? 1.38 : 1.36, "[1.000,0.950]");
  FakeDaemon daemon(Script().expect("watch").send("ok watch\n" + lines).wait_for_hang_up());
  const auto r = run_against(daemon, {"calibrate", "--pad", "0", "--mass-g", "200", "--seconds", "1"});
  CHECK(r.exit_status == 0);
  CHECK(r.err.empty());
  CHECK(r.out ==
        "finger 0's pad: 1.370 N over 1.0 s (101 readings, spread 0.7%) read with scale 1.000; 200.0 g weighs 1.961 N\n"
        "scale 1.432 (was 1.000)\n"
        "in the daemon's configuration (/etc/sdh-teleop/sdh-teleopd.toml), under [tactile], then `sudo systemctl "
        "restart sdh-teleopd`:\n"
        "pad_scale = [1.432, 0.950]\n");
  CHECK(daemon.requests() == std::vector<std::string>{"watch"});
}

TEST_CASE("calibrate without the weight on the pad exits 7 saying so", "[client][e2e]") {
  std::string lines;
  for (int i = 0; i <= 100; ++i) lines += resting_line(i, 0.01 * i, 0.0);
  FakeDaemon daemon(Script().expect("watch").send("ok watch\n" + lines).wait_for_hang_up());
  const auto r = run_against(daemon, {"calibrate", "--pad", "0", "--mass-g", "200", "--seconds", "1"});
  CHECK(r.exit_status == 7);
  CHECK(r.out.empty());
  CHECK_THAT(r.err,
             Catch::Matchers::StartsWith(
                 "sdh-teleop: calibrate: finger 0's pad felt nothing in 101 of 101 readings: is the weight on it"));
}
