// SPDX-License-Identifier: Apache-2.0
#pragma once
// What is between the fingers: one rigid object, loaded from a scenario TOML file.
//
// The object moves in the manipulation plane only (slide x, slide z, hinge about y), which is
// the paper's planar grasp and keeps MuJoCo's contacts stable. Its extent across the plane
// (`depth_mm`, along y) is wider than the pads so that the pads' whole width can touch it.

#include <stdexcept>
#include <string>
#include <vector>

namespace sdh::sim {

enum class ObjectKind { box, cylinder, ellipse, prism };

struct Vertex2 {
  double x_mm = 0.0;
  double z_mm = 0.0;
};

struct ObjectSpec {
  ObjectKind kind = ObjectKind::box;
  double width_mm = 30.0;   ///< box: along x; ellipse: full x axis
  double height_mm = 30.0;  ///< box: along z; ellipse: full z axis
  double radius_mm = 15.0;  ///< cylinder
  /// prism: convex outline, counter-clockwise; the loader moves its centroid to the origin
  std::vector<Vertex2> vertices;
  double depth_mm = 40.0;  ///< extent along y, across the pads
  double mass_kg = 0.05;
  double mu_true = 0.6;  ///< friction against the pads
  /// Initial pose in Σ_O; the object is held there (as if by a person handing it over) until
  /// both fingers touch it.
  double x_mm = 33.0;
  double z_mm = 112.0;
  double angle_rad = 0.0;  ///< counter-clockwise, as the project's φ
};

struct Scenario {
  std::string name;
  std::string description;
  ObjectSpec object;
};

/// A scenario file that cannot be used; what() names the file, the key and the reason.
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

Scenario load_scenario(const std::string& path);
/// The same from TOML text; `origin` stands for the file name in messages.
Scenario parse_scenario(const std::string& toml_text, const std::string& origin);

/// The object's extent along Σ_O's x axis at its initial angle, relative to its centre:
/// {leftmost, rightmost}, in mm. Used to place the fingers for a grasp.
struct ExtentX {
  double min_mm;
  double max_mm;
};
ExtentX extent_x(const ObjectSpec& object);

}  // namespace sdh::sim
