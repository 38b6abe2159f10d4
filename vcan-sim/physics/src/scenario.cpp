// SPDX-License-Identifier: Apache-2.0
#include "sdh/sim/scenario.hpp"

#include "sdh/geometry.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>
#include <vector>

namespace sdh::sim {
namespace {

[[noreturn]] void fail(const std::string& origin, const std::string& key, const std::string& why) {
  throw ScenarioError(origin + ": " + key + ": " + why);
}

/// A required or optional number within [min, max]; integers are accepted where a float is meant.
double number(const toml::table& t, const std::string& origin, const std::string& table_name, const char* name,
              double fallback, bool required, double min_value, double max_value) {
  const std::string key = table_name + "." + name;
  const toml::node* node = t.get(name);
  if (node == nullptr) {
    if (required) fail(origin, key, "missing");
    return fallback;
  }
  const std::optional<double> v = node->value<double>();
  if (!v) fail(origin, key, "not a number");
  if (!std::isfinite(*v) || *v < min_value || *v > max_value) {
    std::ostringstream why;
    why << *v << " is outside [" << min_value << ", " << max_value << "]";
    fail(origin, key, why.str());
  }
  return *v;
}

/// A misspelt optional key would silently fall back to its default: refuse keys not meant for
/// the object's kind.
void check_keys(const toml::table& t, const std::string& origin, const std::string& kind) {
  static const std::vector<std::string> common = {"kind", "depth_mm", "mass_kg",  "mu_true",
                                                  "x_mm", "z_mm",     "angle_deg"};
  std::vector<std::string> allowed = common;
  if (kind == "box" || kind == "ellipse") allowed.insert(allowed.end(), {"width_mm", "height_mm"});
  if (kind == "cylinder") allowed.emplace_back("radius_mm");
  if (kind == "prism") allowed.emplace_back("vertices");
  for (const auto& [key, value] : t) {
    (void)value;
    const std::string name(key.str());
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      fail(origin, "object." + name, "unknown key for a " + kind);
    }
  }
}

ObjectKind kind_of(const std::string& name, const std::string& origin) {
  if (name == "box") return ObjectKind::box;
  if (name == "cylinder") return ObjectKind::cylinder;
  if (name == "ellipse") return ObjectKind::ellipse;
  if (name == "prism") return ObjectKind::prism;
  fail(origin, "object.kind", "\"" + name + "\" is not one of box, cylinder, ellipse, prism");
}

double cross(const Vertex2& o, const Vertex2& a, const Vertex2& b) {
  return (a.x_mm - o.x_mm) * (b.z_mm - o.z_mm) - (a.z_mm - o.z_mm) * (b.x_mm - o.x_mm);
}

std::vector<Vertex2> vertices_of(const toml::table& t, const std::string& origin) {
  const toml::array* list = t["vertices"].as_array();
  if (list == nullptr) fail(origin, "object.vertices", "missing (a prism needs [[x_mm, z_mm], ...])");
  std::vector<Vertex2> out;
  for (const toml::node& item : *list) {
    const toml::array* pair = item.as_array();
    if (pair == nullptr || pair->size() != 2) fail(origin, "object.vertices", "each vertex is [x_mm, z_mm]");
    const std::optional<double> x = pair->get(0)->value<double>();
    const std::optional<double> z = pair->get(1)->value<double>();
    if (!x || !z || std::abs(*x) > 100.0 || std::abs(*z) > 100.0) {
      fail(origin, "object.vertices", "coordinates must be numbers within ±100 mm");
    }
    out.push_back({*x, *z});
  }
  if (out.size() < 3 || out.size() > 32) fail(origin, "object.vertices", "needs 3 to 32 vertices");
  // MuJoCo takes the convex hull of a mesh silently; a non-convex or clockwise outline would
  // then describe a different object than the file says.
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Vertex2& a = out[i];
    const Vertex2& b = out[(i + 1) % out.size()];
    const Vertex2& c = out[(i + 2) % out.size()];
    if (cross(a, b, c) <= 0.0) fail(origin, "object.vertices", "outline is not convex and counter-clockwise");
  }
  // The body's origin is its centre of mass: move the polygon's centroid there.
  double area = 0.0;
  double cx = 0.0;
  double cz = 0.0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Vertex2& a = out[i];
    const Vertex2& b = out[(i + 1) % out.size()];
    const double w = a.x_mm * b.z_mm - b.x_mm * a.z_mm;
    area += 0.5 * w;
    cx += (a.x_mm + b.x_mm) * w / 6.0;
    cz += (a.z_mm + b.z_mm) * w / 6.0;
  }
  for (Vertex2& v : out) {
    v.x_mm -= cx / area;
    v.z_mm -= cz / area;
  }
  return out;
}

}  // namespace

Scenario parse_scenario(const std::string& toml_text, const std::string& origin) {
  toml::table root;
  try {
    root = toml::parse(toml_text, origin);
  } catch (const toml::parse_error& e) {
    std::ostringstream why;
    why << e.description() << " (line " << e.source().begin.line << ")";
    fail(origin, "(syntax)", why.str());
  }
  Scenario s;
  s.name = root["name"].value_or(std::string{});
  if (s.name.empty()) fail(origin, "name", "missing or not a string");
  s.description = root["description"].value_or(std::string{});
  const toml::table* obj = root["object"].as_table();
  if (obj == nullptr) fail(origin, "object", "missing table [object]");
  const auto num = [&](const char* key, double fallback, bool required, double lo, double hi) {
    return number(*obj, origin, "object", key, fallback, required, lo, hi);
  };
  ObjectSpec& o = s.object;
  const std::optional<std::string> kind = (*obj)["kind"].value<std::string>();
  if (!kind) fail(origin, "object.kind", "missing or not a string");
  o.kind = kind_of(*kind, origin);
  check_keys(*obj, origin, *kind);
  for (const auto& [key, value] : root) {
    (void)value;
    if (key.str() != "name" && key.str() != "description" && key.str() != "object") {
      fail(origin, std::string(key.str()), "unknown key");
    }
  }
  switch (o.kind) {
    case ObjectKind::box:
    case ObjectKind::ellipse:
      o.width_mm = num("width_mm", 0.0, true, 5.0, 60.0);
      o.height_mm = num("height_mm", 0.0, true, 5.0, 100.0);
      break;
    case ObjectKind::cylinder: o.radius_mm = num("radius_mm", 0.0, true, 2.5, 30.0); break;
    case ObjectKind::prism: o.vertices = vertices_of(*obj, origin); break;
  }
  o.depth_mm = num("depth_mm", o.depth_mm, false, 5.0, 100.0);
  o.mass_kg = num("mass_kg", 0.0, true, 0.001, 1.0);
  o.mu_true = num("mu_true", 0.0, true, 0.05, 2.0);
  o.x_mm = num("x_mm", o.x_mm, false, -50.0, 120.0);
  o.z_mm = num("z_mm", o.z_mm, false, 0.0, 250.0);
  o.angle_rad = deg_to_rad(num("angle_deg", 0.0, false, -180.0, 180.0));
  return s;
}

Scenario load_scenario(const std::string& path) {
  std::string text;
  {
    FILE* f = std::fopen(path.c_str(), "rb");
    if (f == nullptr) fail(path, "(file)", "cannot be opened");
    char buf[4096];
    std::size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
    std::fclose(f);
  }
  return parse_scenario(text, path);
}

ExtentX extent_x(const ObjectSpec& o) {
  const double c = std::cos(o.angle_rad);
  const double s = std::sin(o.angle_rad);
  // A rotated point (x, z) lands at x·cos − z·sin along Σ_O's x.
  const auto hull_extent = [&](const std::vector<Vertex2>& pts) {
    ExtentX e{1e9, -1e9};
    for (const Vertex2& p : pts) {
      const double x = p.x_mm * c - p.z_mm * s;
      e.min_mm = std::min(e.min_mm, x);
      e.max_mm = std::max(e.max_mm, x);
    }
    return e;
  };
  switch (o.kind) {
    case ObjectKind::box: {
      const double hw = 0.5 * o.width_mm;
      const double hh = 0.5 * o.height_mm;
      return hull_extent({{-hw, -hh}, {hw, -hh}, {hw, hh}, {-hw, hh}});
    }
    case ObjectKind::cylinder: return {-o.radius_mm, o.radius_mm};
    case ObjectKind::ellipse: {
      const double a = 0.5 * o.width_mm;
      const double b = 0.5 * o.height_mm;
      const double half = std::sqrt(a * a * c * c + b * b * s * s);
      return {-half, half};
    }
    case ObjectKind::prism: return hull_extent(o.vertices);
  }
  return {0.0, 0.0};
}

}  // namespace sdh::sim
