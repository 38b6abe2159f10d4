// SPDX-License-Identifier: Apache-2.0
// Scenario files: the shipped ones load, bad ones are refused with file, key and reason.

#include "sim_rig.hpp"

#include <catch2/catch.hpp>

#include <string>

using Catch::Detail::Approx;
using namespace sdh;
using namespace sdh::sim;
using namespace sdh::sim::test;

namespace {

std::string error_of(const std::string& text) {
  try {
    parse_scenario(text, "bad.toml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("Every shipped scenario loads and builds a model") {
  const auto names = shipped_scenarios();
  REQUIRE(names.size() >= 6);
  for (const std::string& name : names) {
    CAPTURE(name);
    const Scenario s = shipped(name);
    CHECK(s.name == name);
    CHECK(s.object.mu_true >= 0.5);
    CHECK(s.object.mu_true <= 0.7);
    const Simulator sim(s);
    CHECK_FALSE(sim.truth().dropped);
    CHECK(sim.truth().object_x_mm == Approx(33.0));
  }
}

TEST_CASE("A prism's outline is centred on its centroid") {
  const Scenario s = shipped("wood_prism");
  double area = 0.0;
  double cx = 0.0;
  const auto& v = s.object.vertices;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double w = v[i].x_mm * v[(i + 1) % v.size()].z_mm - v[(i + 1) % v.size()].x_mm * v[i].z_mm;
    area += 0.5 * w;
    cx += (v[i].x_mm + v[(i + 1) % v.size()].x_mm) * w / 6.0;
  }
  CHECK(cx / area == Approx(0.0).margin(1e-9));
}

TEST_CASE("Bad scenario files name the file, the key and the reason") {
  const std::string head = "name = \"x\"\n[object]\n";
  CHECK(error_of(head + "kind = \"box\"\nwidth_mm = 30\nheight_mm = 30\nmass_kg = 0.02\n") ==
        "bad.toml: object.mu_true: missing");
  CHECK(error_of(head + "kind = \"sphere\"\n").find("object.kind: \"sphere\" is not one of") != std::string::npos);
  CHECK(error_of(head + "kind = \"box\"\nwidth_mm = \"wide\"\n") == "bad.toml: object.width_mm: not a number");
  CHECK(error_of(head + "kind = \"cylinder\"\nradius_mm = 500\n").find("object.radius_mm: 500 is outside") !=
        std::string::npos);
  CHECK(error_of(head + "kind = \"prism\"\nmass_kg = 0.02\nmu_true = 0.5\nvertices = [[0, 0], [10, 10], [10, 0]]\n") ==
        "bad.toml: object.vertices: outline is not convex and counter-clockwise");
  CHECK(error_of(head +
                 "kind = \"box\"\nwidth_mm = 30\nheight_mm = 30\nmass_kg = 0.02\nmu_true = 0.5\nangle_dge = 3\n") ==
        "bad.toml: object.angle_dge: unknown key for a box");
  CHECK(error_of("name = \n").find("bad.toml: (syntax): ") == 0);
  CHECK(error_of("[object]\nkind = \"box\"\n") == "bad.toml: name: missing or not a string");
  CHECK_THROWS_WITH(load_scenario("/nonexistent/s.toml"), "/nonexistent/s.toml: (file): cannot be opened");
}
