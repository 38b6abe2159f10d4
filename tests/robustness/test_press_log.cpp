// SPDX-License-Identifier: Apache-2.0
// The press log (sdh-robustness --press-log) is what the uncertainty model is fitted to
// (tools/robustness/fit-uncertainty): its columns must be what the core adds up, press by press
// (the turn executed and its cone use, a turn the friction check refused, the slips seen),
// so that summing them again with the core's coefficients gives the uncertainty the core reported.
#include "press_log.hpp"

#include "sdh/geometry.hpp"

#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

using namespace sdh;
using namespace sdh::robustness;

namespace {

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  for (std::string f; std::getline(s, f, ',');) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

std::vector<std::string> lines_of(std::FILE* f) {
  std::rewind(f);
  std::vector<std::string> lines;
  std::string line;
  for (int c = std::fgetc(f); c != EOF; c = std::fgetc(f)) {
    if (c == '\n') {
      lines.push_back(line);
      line.clear();
    } else {
      line.push_back(static_cast<char>(c));
    }
  }
  return lines;
}

}  // namespace

TEST_CASE("the press log's turns, cone use and slips seen sum to the uncertainty the core reported") {
  // Episode 1 of seed 7 of the wide draw: a 223 g polygon held to the end, turned at and near the
  // cone's edge (tests/robustness/test_robustness.cpp).
  const EpisodePlan plan = plan_episode(7, 1, Draw::wide);
  const EpisodeResult r = run_episode(plan);
  REQUIRE(r.ending == Ending::completed);
  std::FILE* f = std::tmpfile();
  REQUIRE(f != nullptr);
  write_press_log_header(f);
  write_press_log_rows(f, plan, r);
  const std::vector<std::string> lines = lines_of(f);
  std::fclose(f);
  REQUIRE(lines.size() == r.press_records.size() + 1);
  const std::vector<std::string> header = fields(lines[0]);
  const auto column = [&](const char* name) {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return i;
    }
    FAIL("no column " << name);
    return std::size_t{0};
  };
  const ManipulationParams p;
  double sum_deg = 0.0;
  int executed = 0;
  int refused = 0;
  for (std::size_t n = 1; n < lines.size(); ++n) {
    const std::vector<std::string> row = fields(lines[n]);
    REQUIRE(row.size() == header.size());
    const double turn_deg = std::stod(row[column("turn_deg")]);
    const double cone_use = std::stod(row[column("cone_use")]);
    // An executed press turned by one step; a refused one by nothing, and says why.
    if (row[column("executed")] == "1") {
      ++executed;
      CHECK(turn_deg == Approx(rad_to_deg(p.turn_step_rad)));
    } else {
      CHECK(turn_deg == 0.0);
      refused += row[column("refusal")].empty() ? 0 : 1;
    }
    const double refused_deg = row[column("refusal")] == "friction" ? rad_to_deg(p.turn_step_rad) : 0.0;
    sum_deg += (p.uncertainty_per_turn + p.uncertainty_per_turn_at_cone_edge * cone_use) * turn_deg +
               p.uncertainty_per_friction_refusal * refused_deg +
               rad_to_deg(p.uncertainty_per_slip_mm_rad) * std::stod(row[column("slip_seen_mm")]);
    INFO("press " << row[column("press")]);
    CHECK(std::stod(row[column("uncertainty_deg")]) == Approx(sum_deg).margin(1e-6));
    CHECK((row[column("trusted")] == "1") == (sum_deg <= rad_to_deg(p.trusted_uncertainty_rad) + 1e-9));
    CHECK(std::stod(row[column("error_deg")]) == Approx(r.press_records[n - 1].error_deg));
  }
  // The episode turned and was refused: both kinds of row were checked.
  CHECK(executed > 10);
  CHECK(refused > 0);
}
