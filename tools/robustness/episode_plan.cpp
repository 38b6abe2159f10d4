#include "episode_plan.hpp"

#include "sdh/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

namespace sdh::robustness {
namespace {

using Random = std::mt19937_64;

double uniform(Random& random, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(random); }
int uniform_int(Random& random, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(random); }

/// A box outline with each corner replaced by an arc of `corner_mm`, counter-clockwise.
std::vector<sim::Vertex2> rounded_box(double width_mm, double height_mm, double corner_mm) {
  constexpr int kArcPoints = 4;  // per corner; 16 in all, within the loader's 32
  const double hw = 0.5 * width_mm - corner_mm;
  const double hh = 0.5 * height_mm - corner_mm;
  const double centres[4][2] = {{hw, -hh}, {hw, hh}, {-hw, hh}, {-hw, -hh}};
  std::vector<sim::Vertex2> out;
  for (int c = 0; c < 4; ++c) {
    const double start = -0.5 * std::numbers::pi + c * 0.5 * std::numbers::pi;
    for (int k = 0; k < kArcPoints; ++k) {
      const double a = start + 0.5 * std::numbers::pi * k / (kArcPoints - 1);
      out.push_back({centres[c][0] + corner_mm * std::cos(a), centres[c][1] + corner_mm * std::sin(a)});
    }
  }
  return out;
}

/// An irregular hexagon with two parallel sides `width_mm` apart facing the pads, like the shipped
/// wooden offcut: the sides' ends and the top and bottom vertices are drawn. A grasp on faces
/// that are not parallel starts outside the friction cone, which no turning controller can mend.
std::vector<sim::Vertex2> irregular_prism(Random& random, double width_mm, double height_mm) {
  const double hw = 0.5 * width_mm;
  const double side = 0.5 * height_mm;
  const double corners[4] = {uniform(random, 0.4, 0.8) * side, uniform(random, 0.4, 0.8) * side,
                             uniform(random, 0.4, 0.8) * side, uniform(random, 0.4, 0.8) * side};
  // Beyond the farther of its two neighbouring corners, the top and bottom vertices keep the
  // outline strictly convex wherever they sit between the sides.
  const double bottom = std::max(corners[0], corners[1]) + uniform(random, 0.1, 0.4) * side;
  const double top = std::max(corners[2], corners[3]) + uniform(random, 0.1, 0.4) * side;
  return {{-hw, -corners[0]}, {uniform(random, -0.6, 0.6) * hw, -bottom}, {hw, -corners[1]},
          {hw, corners[2]},   {uniform(random, -0.6, 0.6) * hw, top},     {-hw, corners[3]}};
}

std::string toml_outline(const std::vector<sim::Vertex2>& outline) {
  std::ostringstream s;
  s << "vertices = [";
  for (std::size_t i = 0; i < outline.size(); ++i) s << (i ? ", [" : "[") << outline[i].x_mm << ", " << outline[i].z_mm << "]";
  s << "]\n";
  return s.str();
}

/// The object as scenario TOML, so the emulator's own loader checks it (ranges, convexity) and
/// centres a prism's outline on its centroid, as for a shipped scenario.
std::string object_toml(Random& random, ObjectFamily family) {
  std::ostringstream s;
  s.precision(10);
  // Across the grasp 27–40 mm, as the shipped objects the pads reach (the 25 mm tube is not).
  const double width_mm = uniform(random, 27.0, 40.0);
  const double height_mm = uniform(random, 25.0, 50.0);
  switch (family) {
    case ObjectFamily::box:
      s << "kind = \"box\"\nwidth_mm = " << width_mm << "\nheight_mm = " << height_mm << "\n";
      break;
    case ObjectFamily::cylinder:
      s << "kind = \"cylinder\"\nradius_mm = " << 0.5 * width_mm << "\n";
      break;
    case ObjectFamily::ellipse:
      s << "kind = \"ellipse\"\nwidth_mm = " << width_mm << "\nheight_mm = " << uniform(random, 0.8, 1.5) * width_mm
        << "\n";
      break;
    case ObjectFamily::rounded_box:
      s << "kind = \"prism\"\n" << toml_outline(rounded_box(width_mm, height_mm, uniform(random, 2.0, 8.0)));
      break;
    case ObjectFamily::prism:
      s << "kind = \"prism\"\n" << toml_outline(irregular_prism(random, width_mm, height_mm));
      break;
  }
  s << "depth_mm = " << uniform(random, 30.0, 50.0) << "\n";
  s << "mass_kg = " << uniform(random, 0.015, 0.060) << "\n";
  s << "mu_true = " << uniform(random, 0.45, 0.9) << "\n";
  // Handed over where the distal pads meet it: off the hand's centre line by up to 3 mm, at the
  // shipped scenarios' heights, tilted by up to 6°.
  s << "x_mm = " << 33.0 + uniform(random, -3.0, 3.0) << "\n";
  s << "z_mm = " << uniform(random, 108.0, 126.0) << "\n";
  s << "angle_deg = " << uniform(random, -6.0, 6.0) << "\n";
  return s.str();
}

/// Runs of presses: long pushes into a limit (50–90 presses), alternations (one press each way,
/// 6–20 in all) and short runs (1–25), until 150–250 presses.
std::vector<daemon::Verb> press_sequence(Random& random) {
  std::vector<daemon::Verb> presses;
  const int total = uniform_int(random, 150, 250);
  while (static_cast<int>(presses.size()) < total) {
    daemon::Verb sense = uniform_int(random, 0, 1) ? daemon::Verb::ccw : daemon::Verb::cw;
    const double kind = uniform(random, 0.0, 1.0);
    if (kind < 0.2) {
      const int n = uniform_int(random, 6, 20);
      for (int k = 0; k < n; ++k) {
        presses.push_back(sense);
        sense = sense == daemon::Verb::ccw ? daemon::Verb::cw : daemon::Verb::ccw;
      }
    } else {
      const int n = kind < 0.5 ? uniform_int(random, 50, 90) : uniform_int(random, 1, 25);
      presses.insert(presses.end(), static_cast<std::size_t>(n), sense);
    }
  }
  presses.resize(static_cast<std::size_t>(total));
  return presses;
}

}  // namespace

double lowest_z_mm(const sim::ObjectSpec& object) {
  // Turned a further 90°, the object's extent along x is its extent along z, mirrored.
  sim::ObjectSpec turned = object;
  turned.angle_rad += 0.5 * std::numbers::pi;
  return object.z_mm - sim::extent_x(turned).max_mm;
}

const char* to_string(ObjectFamily family) {
  switch (family) {
    case ObjectFamily::box: return "box";
    case ObjectFamily::cylinder: return "cylinder";
    case ObjectFamily::ellipse: return "ellipse";
    case ObjectFamily::rounded_box: return "rounded_box";
    case ObjectFamily::prism: return "prism";
  }
  return "?";
}

EpisodePlan plan_episode(std::uint64_t seed, int index) {
  std::seed_seq seeds{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                      static_cast<std::uint32_t>(index)};
  Random random(seeds);
  EpisodePlan plan;
  plan.seed = seed;
  plan.index = index;
  plan.family = static_cast<ObjectFamily>(uniform_int(random, 0, kObjectFamilies - 1));
  const std::string name = std::string(to_string(plan.family)) + "_" + std::to_string(index);
  const std::string toml = "name = \"" + name + "\"\n[object]\n" + object_toml(random, plan.family);
  plan.scenario = sim::parse_scenario(toml, "episode " + std::to_string(index) + " of seed " + std::to_string(seed));
  plan.presses = press_sequence(random);
  return plan;
}

std::string describe(const EpisodePlan& plan) {
  const sim::ObjectSpec& o = plan.scenario.object;
  const sim::ExtentX extent = sim::extent_x(o);
  std::ostringstream s;
  s.precision(3);
  s << to_string(plan.family) << " across " << extent.max_mm - extent.min_mm << " mm, " << o.mass_kg * 1000.0
    << " g, mu " << o.mu_true << ", at x " << o.x_mm << " z " << o.z_mm << " tilt " << rad_to_deg(o.angle_rad)
    << "°, lowest z " << lowest_z_mm(o) << "; presses ";
  // Run-length form: +12 is twelve ccw presses, -3 three cw.
  for (std::size_t i = 0; i < plan.presses.size();) {
    std::size_t j = i;
    while (j < plan.presses.size() && plan.presses[j] == plan.presses[i]) ++j;
    s << (plan.presses[i] == daemon::Verb::ccw ? "+" : "-") << j - i << (j < plan.presses.size() ? " " : "");
    i = j;
  }
  return s.str();
}

}  // namespace sdh::robustness
