// SPDX-License-Identifier: Apache-2.0
// The interactive view on a real terminal: sdh-teleop in a detached tmux pane of 80×24 against
// the fake daemon, its screen read back with capture-pane. What the operator sees at the size of
// a plain terminal: every row there, none cut at the edge, keys sent, an old link shown stale.
#include "fake_daemon.hpp"

#include "client_process.hpp"

#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

using namespace sdh::client::test;
using Script = FakeDaemon::Script;

namespace {

/// A shell command's standard output, and whether it exited 0.
struct Output {
  bool ok = false;
  std::string text;
};

Output run(const std::string& command) {
  Output out;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return out;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.text.append(buffer, n);
  const int status = ::pclose(pipe);
  out.ok = status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  return out;
}

/// A tmux server of the test's own (its socket in a fresh directory, no configuration read)
/// with one 80×24 session running the client; killed with its server at the end.
class Tmux {
 public:
  explicit Tmux(const std::string& client_command)
      : directory_(make_temporary_directory()), tmux_("tmux -u -f /dev/null -S " + directory_ + "/tmux.sock") {
    // UTF-8 for φ, °, ← and →; a TERM tmux provides terminfo for.
    started_ = run(tmux_ + " new-session -d -s view -x 80 -y 24 \"env LANG=C.UTF-8 LC_ALL=C.UTF-8 TERM=screen " +
                   client_command + "\"")
                   .ok;
  }
  Tmux(const Tmux&) = delete;
  Tmux& operator=(const Tmux&) = delete;
  ~Tmux() {
    run(tmux_ + " kill-server 2>/dev/null");
    remove_temporary_directory(directory_);
  }

  bool started() const { return started_; }
  /// The pane's lines as the terminal shows them.
  std::vector<std::string> screen() const {
    std::vector<std::string> lines;
    std::istringstream in(run(tmux_ + " capture-pane -p -t view").text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
  }
  void keys(const std::string& keys) const { run(tmux_ + " send-keys -t view " + keys); }
  /// Waits until some line of the screen holds `text`.
  bool shows(const std::string& text) const {
    return wait_until([&] {
      for (const std::string& line : screen()) {
        if (line.find(text) != std::string::npos) return true;
      }
      return false;
    });
  }

 private:
  std::string directory_;
  std::string tmux_;
  bool started_ = false;
};

/// Characters, not bytes: φ, ° and the arrows take one column each.
std::size_t columns(const std::string& line) {
  std::size_t n = 0;
  for (const char c : line) n += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  return n;
}

std::string trimmed(std::string line) {
  while (!line.empty() && line.back() == ' ') line.pop_back();
  return line;
}

const std::string kStatus =
    "ok {\"tick\":1,\"limits\":{\"turn_step_deg\":0.25,\"friction_coefficient\":0.4,\"max_squeeze_mm\":6,"
    "\"max_grip_force_n\":8,\"max_input_age_s\":0.25,\"max_queued_steps\":50},\"resumed_grasp\":false}\n";

/// A busy tick: faults latched, a refusal, a raised band, the axes powering.
const std::string kTelemetry =
    "{\"tick\":42,\"time_s\":12.500,\"state\":\"grasp\",\"command\":\"cw\",\"event\":\"turn_refused\","
    "\"refusal\":\"friction\",\"grasped\":true,\"orientation_deg\":-14.880,\"pad_force_n\":[2.250,1.980],"
    "\"grasp_force_n\":2.112,\"s_f\":true,\"s_g\":false,\"joints_deg\":[-10.000,20.000,5.000,-2.500],"
    "\"targets_deg\":[-9.000,21.000,6.000,-1.500],\"squeeze_mm\":0.250,\"queued_steps\":2,"
    "\"faults\":[\"tactile_stale\"],\"joint_link\":\"up\",\"tactile_link\":\"up\",\"joints_age_s\":0.002,"
    "\"tactile_age_s\":0.020,\"grip_raise_n\":1.000,\"force_band_n\":[2.500,5.500],"
    "\"orientation_uncertainty_deg\":0.400,\"orientation_trusted\":true,\"axes\":\"powering\","
    "\"after_axes\":\"close\"}\n";

}  // namespace

TEST_CASE("the view fits 80×24 whole, sends keys and shows an old link stale", "[client][e2e][tui]") {
  REQUIRE(run("command -v tmux >/dev/null").ok);  // scripts/install-deps installs it
  FakeDaemon daemon(Script()
                        .expect("status --json")
                        .send(kStatus)
                        .expect("watch")
                        .send("ok watch\n" + kTelemetry)
                        .expect("close")
                        .send("ok close\n")
                        .wait_for_hang_up());
  Tmux tmux(std::string(SDH_TELEOP_BINARY) + " --socket " + daemon.socket_path());
  REQUIRE(tmux.started());
  REQUIRE(tmux.shows("limit: friction cone at 12.50 s"));

  const std::vector<std::string> screen = tmux.screen();
  REQUIRE(screen.size() == 24);
  std::string all;
  for (const std::string& line : screen) {
    INFO(line);
    // A line that reaches the last column was cut there: every row must end short of it.
    CHECK(columns(trimmed(line)) < 80);
    all += line + '\n';
  }
  INFO(all);
  CHECK(screen[1].find("x clear faults  q quit") != std::string::npos);  // the key line, whole
  for (const char* shown : {"-14.88° ± 0.4°", "2.50–5.50 N  raised 1.00 N by slips  force outside",
                            "Δφ 0.25°/step  μ 0.40  squeeze ≤ 6.0 mm  grip ≤ 8.0 N", "2 turn step(s) of 50",
                            "tactile_stale   (x clears them once their cause is gone)",
                            "powering, the base turning to opposed; then close", "last error"}) {
    CHECK(all.find(shown) != std::string::npos);
  }

  tmux.keys("c");
  CHECK(tmux.shows("close: ok close"));
  // No telemetry since the first line: its readings are too old to act on by now.
  CHECK(tmux.shows("joint stale"));
  CHECK(tmux.shows("-10.00°  20.00°  5.00°  -2.50°  stale"));
  tmux.keys("q");
  daemon.join();
  CHECK(daemon.requests() == std::vector<std::string>{"status --json", "watch", "close"});
  CHECK(daemon.problems() == std::vector<std::string>{});
}
