// SPDX-License-Identifier: Apache-2.0
// tools/demo/plot-session on what sdh-teleop itself captured: a `record` CSV and a `watch`
// capture of the same telemetry, as from a real hand (no emulator truth, no scripted presses).
// The client writes the files, so a column renamed on one side and not the other fails here.
#include "client_process.hpp"
#include "fake_daemon.hpp"

#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

using namespace sdh::client::test;
using Script = FakeDaemon::Script;

namespace {

/// A grasp turned clockwise a step every 5 ticks, refused at the friction cone twice, the
/// grasp force leaving its band on the last 10 ticks.
std::string turning_session() {
  std::string lines;
  for (int i = 0; i < 40; ++i) {
    char line[900];
    std::snprintf(line, sizeof line,
                  "{\"tick\":%d,\"time_s\":%.3f,\"state\":\"grasp\",\"command\":\"none\",\"event\":\"none\","
                  "\"refusal\":\"%s\",\"grasped\":true,\"orientation_deg\":%.3f,\"contact_segment_deg\":%.3f,"
                  "\"pad_force_n\":[2.000,2.100],\"grasp_force_n\":%.3f,\"s_f\":true,\"s_g\":true,\"s_g_turn\":null,"
                  "\"joints_deg\":[-10.000,20.000,5.000,-2.500],\"targets_deg\":[-10.000,20.000,5.000,-2.500],"
                  "\"squeeze_mm\":0.100,\"queued_steps\":0,\"faults\":[],\"joint_link\":\"up\",\"tactile_link\":\"up\","
                  "\"joints_age_s\":0.001,\"tactile_age_s\":null,\"force_band_n\":[1.500,4.500],"
                  "\"orientation_uncertainty_deg\":0.100,\"orientation_trusted\":true}\n",
                  i, 5.0 + 0.01 * i, i == 20 || i == 30 ? "friction" : "none", -0.25 * (i / 5), -0.2 * (i / 5),
                  i < 30 ? 2.05 : 4.75);
    lines += line;
  }
  return lines;
}

struct Plot {
  bool ok = false;
  std::string out;
};

Plot plot_session(const std::string& capture) {
  Plot p;
  FILE* pipe = ::popen(("'" SDH_PLOT_SESSION "' '" + capture + "' --title test 2>&1").c_str(), "r");
  REQUIRE(pipe != nullptr);
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) p.out.append(buffer, n);
  const int status = ::pclose(pipe);
  p.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  return p;
}

bool is_png(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  in.read(magic, sizeof magic);
  return in && std::string(magic, 8) == "\x89PNG\r\n\x1a\n";
}

void check_summary(const Plot& p) {
  INFO(p.out);
  CHECK(p.ok);
  CHECK(p.out.find("  capture:               40 records over 0.39 s of daemon time") != std::string::npos);
  CHECK(p.out.find("  orientation:           -1.75° to +0.00° while held") != std::string::npos);
  CHECK(p.out.find("  refusals:              2 (friction 2; 2 at a limit)") != std::string::npos);
  CHECK(p.out.find("  grasp force in band:   75.0% of 40 ticks held") != std::string::npos);
}

}  // namespace

TEST_CASE("plot-session plots a plain record CSV and a watch capture of the client's", "[client][e2e][plot]") {
  const std::string directory = make_temporary_directory();
  const std::string csv = directory + "/hand.csv";
  const std::string session = turning_session();
  FakeDaemon recorded(Script().expect("watch").send("ok watch\n" + session).hang_up());
  const auto r = run_client({"--socket", recorded.socket_path(), "record", csv});
  recorded.join();
  REQUIRE(r.err.find("recorded 40 row(s)") != std::string::npos);
  const Plot from_csv = plot_session(csv);
  check_summary(from_csv);
  // The record's wall clock is named with the span.
  CHECK(from_csv.out.find("Z to ") != std::string::npos);
  CHECK(is_png(directory + "/hand.png"));

  FakeDaemon watched(Script().expect("watch").send("ok watch\n" + session).hang_up());
  const auto w = run_client({"--socket", watched.socket_path(), "watch"});
  watched.join();
  REQUIRE(w.out == session);
  const std::string jsonl = directory + "/hand-watch.jsonl";
  std::ofstream(jsonl) << w.out;
  check_summary(plot_session(jsonl));
  CHECK(is_png(directory + "/hand-watch.png"));
  remove_temporary_directory(directory);
}
