// SPDX-License-Identifier: Apache-2.0
#include "episode_plan.hpp"

#include "sdh/geometry.hpp"
#include "sdh/params.hpp"
#include "sdh/sim/mjcf.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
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
  for (std::size_t i = 0; i < outline.size(); ++i)
    s << (i ? ", [" : "[") << outline[i].x_mm << ", " << outline[i].z_mm << "]";
  s << "]\n";
  return s.str();
}

/// The v1 object as scenario TOML, so the emulator's own loader checks it (ranges, convexity)
/// and centres a prism's outline on its centroid, as for a shipped scenario. Unchanged since it
/// was the only draw: its random stream is what makes a v1 episode.
std::string object_toml_v1(Random& random, ObjectFamily family) {
  std::ostringstream s;
  s.precision(10);
  // Across the grasp 27–40 mm, as the shipped objects the pads reach (the 25 mm tube is not).
  const double width_mm = uniform(random, 27.0, 40.0);
  const double height_mm = uniform(random, 25.0, 50.0);
  switch (family) {
    case ObjectFamily::box:
      s << "kind = \"box\"\nwidth_mm = " << width_mm << "\nheight_mm = " << height_mm << "\n";
      break;
    case ObjectFamily::cylinder: s << "kind = \"cylinder\"\nradius_mm = " << 0.5 * width_mm << "\n"; break;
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
    default: break;  // v1 draws the first five families only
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

// ---- The wide draw ----------------------------------------------------------------------------

/// Where a closing finger's fingertip pad meets the object, from the hand's geometry. Closing
/// moves each finger from the open towards the closed pose in joint space at equal speeds, and
/// both poses put the distal link at the same angle γ = θp + θd (10°), so γ stays put and only
/// θp changes: the pad meets a straight face at the one point of its surface whose normal is the
/// face's (a = γ + the face's tilt along the R60 arc, a = 0 where the arc meets the flat part).
/// Upright faces are met where the arc's normal is horizontal, z ≈ 125–127 mm for every width
/// (the "z ≈ 127 mm" of the shipped scenarios); a face tilted by e degrees about 1 mm higher or
/// lower per degree.
struct Hand {
  HandGeometry geometry{};
  ManipulationParams params{};
  sim::ProximalPadShape proximal{sim::ModelTuning{}.proximal_pad};
  double gamma_rad() const { return params.open_pose.proximal_rad + params.open_pose.distal_rad; }
  double arc_end_rad() const { return geometry.tip_pad.arc_length_mm / geometry.tip_pad.arc_radius_mm; }
};

struct Point {
  double x = 0.0;
  double z = 0.0;
};

/// Finger 0's pad point at arc angle `a` in Σ_O, its proximal joint at `proximal_rad`.
Point pad_point(const Hand& hand, double proximal_rad, double a) {
  const FingertipPadShape& pad = hand.geometry.tip_pad;
  const double px = pad.arc_center_mm.x() + pad.arc_radius_mm * std::sin(a);
  const double py = pad.arc_center_mm.y() + pad.arc_radius_mm * std::cos(a);
  const double g = hand.gamma_rad();
  const double l1 = hand.geometry.proximal_link_mm;
  return {l1 * std::sin(proximal_rad) + px * std::sin(g) + py * std::cos(g),
          l1 * std::cos(proximal_rad) + px * std::cos(g) - py * std::sin(g)};
}

/// A straight face in Σ_O: from `a` to `b`, its outward normal `n` (unit).
struct Face {
  Point a, b, n;
};

struct PadContact {
  bool ok = false;
  Point at;
  double proximal_rad = 0.0;
  double arc_rad = 0.0;
};

/// Where finger 0 closing meets the face's line: the pad point whose normal is −n, as the
/// proximal joint turns in. Not ok when that point is not on the arc (a pad's edge would meet
/// it) or the finger would have to start inside the object.
PadContact meet_face(const Hand& hand, const Face& face) {
  PadContact c;
  const double e = std::atan2(-face.n.z, -face.n.x);  // the pad normal's elevation
  c.arc_rad = hand.gamma_rad() + e;
  const double margin = deg_to_rad(1.0);
  if (c.arc_rad < margin || c.arc_rad > hand.arc_end_rad() - margin) return c;
  const auto gap = [&](double q) {
    const Point p = pad_point(hand, q, c.arc_rad);
    return (p.x - face.a.x) * face.n.x + (p.z - face.a.z) * face.n.z;
  };
  double lo = hand.params.open_pose.proximal_rad + deg_to_rad(0.5);
  double hi = hand.params.closed_pose.proximal_rad;
  if (gap(lo) <= 0.0 || gap(hi) > 0.0) return c;  // touching at the start, or out of reach
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (gap(mid) > 0.0 ? lo : hi) = mid;
  }
  c.proximal_rad = hi;
  c.at = pad_point(hand, hi, c.arc_rad);
  c.ok = true;
  return c;
}

/// The object's outline in Σ_O at pose (x, z, tilt), the loader's centred vertices.
std::vector<Point> placed(const std::vector<sim::Vertex2>& outline, double x, double z, double tilt_rad) {
  const double c = std::cos(tilt_rad);
  const double s = std::sin(tilt_rad);
  std::vector<Point> out;
  for (const sim::Vertex2& v : outline) out.push_back({x + v.x_mm * c - v.z_mm * s, z + v.x_mm * s + v.z_mm * c});
  return out;
}

/// The edge facing finger 0 (left, `left`) or finger 2: its outward normal nearest ∓x.
Face facing(const std::vector<Point>& outline, bool left) {
  Face best;
  double best_dot = -2.0;
  for (std::size_t i = 0; i < outline.size(); ++i) {
    const Point a = outline[i];
    const Point b = outline[(i + 1) % outline.size()];
    const double len = std::hypot(b.x - a.x, b.z - a.z);
    const Point n{(b.z - a.z) / len, -(b.x - a.x) / len};
    const double dot = left ? -n.x : n.x;
    if (dot > best_dot) {
      best_dot = dot;
      best = {a, b, n};
    }
  }
  return best;
}

Face mirrored(const Hand& hand, const Face& f) {
  const double w = hand.geometry.base_distance_mm;
  return {{w - f.b.x, f.b.z}, {w - f.a.x, f.a.z}, {-f.n.x, f.n.z}};
}

/// How far along the face (from its end a) the point lies, mm.
double along(const Face& f, const Point& p) {
  const double len = std::hypot(f.b.x - f.a.x, f.b.z - f.a.z);
  return ((p.x - f.a.x) * (f.b.x - f.a.x) + (p.z - f.a.z) * (f.b.z - f.a.z)) / len;
}

double length(const Face& f) { return std::hypot(f.b.x - f.a.x, f.b.z - f.a.z); }

/// How one side of the object meets its pad.
enum class SideKind {
  face,    ///< a straight face: the pad meets it where meet_face says
  vertex,  ///< a corner points at the pad (the heptagon's side opposite a flat)
  round,   ///< a circular arc about `round_centre` (the D-profile's round side)
};

/// An object drawn for the wide draw before its placement: the scenario's [object] keys but the
/// pose, and for an outline, how each side meets its pad.
struct Shape {
  std::string keys;
  std::vector<sim::Vertex2> outline;  ///< as given, before the loader centres it
  SideKind left = SideKind::face;
  SideKind right = SideKind::face;
  sim::Vertex2 round_centre;  ///< in the outline's coordinates, before centring
  bool curved = false;        ///< cylinder or ellipse: no outline, placed as v1 places them
};

std::vector<sim::Vertex2> box_outline(double w, double h) {
  return {{-0.5 * w, -0.5 * h}, {0.5 * w, -0.5 * h}, {0.5 * w, 0.5 * h}, {-0.5 * w, 0.5 * h}};
}

/// A regular n-gon `width_mm` across the grasp with a flat facing finger 2 (facing finger 0
/// when `flat_left`): for even n flats face both pads, for the heptagon a corner faces the other.
std::vector<sim::Vertex2> polygon_outline(int n, double width_mm, bool flat_left) {
  const double half = std::numbers::pi / n;
  const double r = n % 2 == 0 ? width_mm / (2.0 * std::cos(half)) : width_mm / (1.0 + std::cos(half));
  std::vector<sim::Vertex2> out;
  for (int k = 0; k < n; ++k) {
    const double a = half + 2.0 * half * k + (flat_left ? std::numbers::pi : 0.0);
    out.push_back({r * std::cos(a), r * std::sin(a)});
  }
  return out;
}

/// A disc of radius `width_mm / (1 + cut)` cut by a flat `cut · r` from its centre, the flat
/// facing finger 0 (`flat_left`) or finger 2; the round in 25 chords (the loader allows 32).
std::vector<sim::Vertex2> d_outline(double width_mm, double cut, bool flat_left, sim::Vertex2& centre) {
  const double r = width_mm / (1.0 + cut);
  // The flat at x = −cut·r, the round's far point at x = r: width (1 + cut)·r, centred across.
  const double shift = 0.5 * (r - cut * r) - r;  // puts x from −w/2 to w/2
  const double end = std::acos(-cut);            // the round's ends, from the +x axis
  constexpr int kPoints = 26;
  std::vector<sim::Vertex2> out;
  for (int k = 0; k < kPoints; ++k) {
    const double a = -end + 2.0 * end * k / (kPoints - 1);
    out.push_back({r * std::cos(a) + shift + r, r * std::sin(a)});
  }
  centre = {shift + r, 0.0};
  if (flat_left) return out;
  // Mirrored in x, the order reversed to stay counter-clockwise.
  std::vector<sim::Vertex2> mirror;
  for (auto it = out.rbegin(); it != out.rend(); ++it) mirror.push_back({-it->x_mm, it->z_mm});
  centre.x_mm = -centre.x_mm;
  return mirror;
}

/// A trapezoid `width_mm` across at mid-height, `height_mm` tall, whose sides lean in by
/// `left_rad` and `right_rad` towards the narrow end, the narrow end up unless `narrow_down`.
std::vector<sim::Vertex2> wedge_outline(double width_mm, double height_mm, double left_rad, double right_rad,
                                        bool narrow_down) {
  const double s = narrow_down ? -1.0 : 1.0;
  const double hh = 0.5 * height_mm;
  const auto left_x = [&](double z) { return -0.5 * width_mm + s * z * std::tan(left_rad); };
  const auto right_x = [&](double z) { return 0.5 * width_mm - s * z * std::tan(right_rad); };
  return {{left_x(-hh), -hh}, {right_x(-hh), -hh}, {right_x(hh), hh}, {left_x(hh), hh}};
}

std::vector<sim::Vertex2> centred(std::vector<sim::Vertex2> v, sim::Vertex2& point) {
  double area = 0.0, cx = 0.0, cz = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const sim::Vertex2& a = v[i];
    const sim::Vertex2& b = v[(i + 1) % v.size()];
    const double w = a.x_mm * b.z_mm - b.x_mm * a.z_mm;
    area += 0.5 * w;
    cx += (a.x_mm + b.x_mm) * w / 6.0;
    cz += (a.z_mm + b.z_mm) * w / 6.0;
  }
  for (sim::Vertex2& p : v) p = {p.x_mm - cx / area, p.z_mm - cz / area};
  point = {point.x_mm - cx / area, point.z_mm - cz / area};
  return v;
}

// Across the grasp. The v1 draw kept to 27–40 mm because the 25 mm tube was once out of reach,
// when it sat between the proximal links; placed where the fingertip pads close it is reached,
// and so is far more. The limits, from the hand's geometry and checked by single episodes:
// wide, the fingers' open pose (θp = −15°) leaves its pads' innermost points 0.9 mm outside
// x = 0 and 66 mm, so with the ±3 mm of the hand-over's x a 56 mm object still clears them by
// 2 mm at the start; narrow, the closed pose (θp = 12°) reaches past the centre line, so
// closing meets any object; 12 mm is the narrowest tried (a 12 mm cylinder, a 12.3 mm box and a
// 13 mm rounded box were grasped on the distal pads and turned), narrower was not.
constexpr double kMinWidth_mm = 12.0;
constexpr double kMaxWidth_mm = 56.0;
/// The pads' contacts keep this far from a face's ends (a texel is 3.4 mm): the distal pads,
/// not the corners, meet the object.
constexpr double kFaceMargin_mm = 3.0;

Shape draw_shape(Random& random, ObjectFamily family) {
  std::ostringstream s;
  s.precision(10);
  Shape shape;
  const double width_mm = uniform(random, kMinWidth_mm, kMaxWidth_mm);
  // Boxes and prisms about as tall as wide: 16 mm at least, so that tilted by 6° (which puts
  // the two pads' contacts some 12 mm apart in height) both still meet their faces.
  const double height_mm = std::clamp(width_mm * uniform(random, 0.7, 1.6), 16.0, 70.0);
  const auto prism = [&](const std::vector<sim::Vertex2>& outline) {
    shape.outline = outline;
    s << "kind = \"prism\"\n" << toml_outline(outline);
  };
  switch (family) {
    case ObjectFamily::box:
      shape.outline = box_outline(width_mm, height_mm);
      s << "kind = \"box\"\nwidth_mm = " << width_mm << "\nheight_mm = " << height_mm << "\n";
      break;
    case ObjectFamily::tall_bar: {
      // 2–4 times as tall as wide, within the loader's 100 mm for a box's height: the width
      // drawn is scaled into what that leaves (up to 50 mm at twice, 25 mm at four times).
      const double ratio = uniform(random, 2.0, 4.0);
      const double widest = std::min(kMaxWidth_mm, 100.0 / ratio);
      const double w =
          kMinWidth_mm + (width_mm - kMinWidth_mm) * (widest - kMinWidth_mm) / (kMaxWidth_mm - kMinWidth_mm);
      const double h = std::min(100.0, ratio * w);  // rounding must not reach past the loader's range
      shape.outline = box_outline(w, h);
      s << "kind = \"box\"\nwidth_mm = " << w << "\nheight_mm = " << h << "\n";
      break;
    }
    case ObjectFamily::cylinder:
      shape.curved = true;
      s << "kind = \"cylinder\"\nradius_mm = " << 0.5 * width_mm << "\n";
      break;
    case ObjectFamily::ellipse:
      shape.curved = true;
      s << "kind = \"ellipse\"\nwidth_mm = " << width_mm << "\nheight_mm = " << uniform(random, 0.8, 1.5) * width_mm
        << "\n";
      break;
    case ObjectFamily::rounded_box: {
      const double corner = std::min(uniform(random, 2.0, 8.0), 0.25 * std::min(width_mm, height_mm));
      prism(rounded_box(width_mm, height_mm + 2.0 * corner, corner));
      break;
    }
    case ObjectFamily::prism: prism(irregular_prism(random, width_mm, height_mm + 8.0)); break;
    case ObjectFamily::polygon: {
      const int n = uniform_int(random, 6, 8);
      const bool flat_left = uniform_int(random, 0, 1) == 1;
      prism(polygon_outline(n, width_mm, flat_left));
      if (n % 2 == 1) (flat_left ? shape.right : shape.left) = SideKind::vertex;
      break;
    }
    case ObjectFamily::d_profile: {
      const bool flat_left = uniform_int(random, 0, 1) == 1;
      prism(d_outline(width_mm, uniform(random, 0.0, 0.4), flat_left, shape.round_centre));
      (flat_left ? shape.right : shape.left) = SideKind::round;
      break;
    }
    case ObjectFamily::wedge: {
      // A total taper of 2–16°, shared unevenly between the two sides, either end up.
      const double taper = deg_to_rad(uniform(random, 2.0, 16.0));
      const double share = uniform(random, 0.2, 0.8);
      const double h = std::clamp(width_mm * uniform(random, 0.9, 2.0), 20.0, 80.0);
      prism(wedge_outline(width_mm, h, share * taper, (1.0 - share) * taper, uniform_int(random, 0, 1) == 1));
      break;
    }
  }
  s << "depth_mm = " << uniform(random, 30.0, 50.0) << "\n";
  // Log-uniform, so that light and heavy objects are both well represented.
  s << "mass_kg = " << std::exp(uniform(random, std::log(0.015), std::log(0.300))) << "\n";
  s << "mu_true = " << uniform(random, 0.40, 0.9) << "\n";
  shape.keys = s.str();
  return shape;
}

struct Pose {
  double x_mm = 33.0;
  double z_mm = 112.0;
  double tilt_rad = 0.0;
  double pinch_above_centre_mm = std::numeric_limits<double>::quiet_NaN();
};

/// Whether finger 0's proximal pad, at `proximal_rad`, stays clear of the outline (a tall or
/// wide object reaching down between the proximal links).
bool proximal_clear(const Hand& hand, const std::vector<Point>& outline, double proximal_rad) {
  const double c = std::cos(proximal_rad);
  const double s = std::sin(proximal_rad);
  const double inset = hand.proximal.surface_x_mm + 1.0;  // 1 mm clear of the surface
  for (double t = hand.proximal.start_z_mm; t <= hand.proximal.start_z_mm + hand.proximal.length_mm; t += 2.0) {
    const Point p{t * s + inset * c, t * c - inset * s};
    bool inside = true;
    for (std::size_t i = 0; i < outline.size() && inside; ++i) {
      const Point a = outline[i];
      const Point b = outline[(i + 1) % outline.size()];
      inside = (b.x - a.x) * (p.z - a.z) - (b.z - a.z) * (p.x - a.x) > 0.0;
    }
    if (inside) return false;
  }
  return true;
}

std::vector<Point> mirrored(const Hand& hand, const std::vector<Point>& outline) {
  std::vector<Point> out;
  for (auto it = outline.rbegin(); it != outline.rend(); ++it)
    out.push_back({hand.geometry.base_distance_mm - it->x, it->z});
  return out;
}

/// Places an outlined object so that both pads meet it where SideKind says, at least
/// kFaceMargin_mm from a face's ends, with its centre anywhere the faces allow above or below
/// the pinch: drawn tilts and heights are tried until one fits.
std::optional<Pose> place(Random& random, const Hand& hand, const Shape& shape) {
  sim::Vertex2 round = shape.round_centre;
  const std::vector<sim::Vertex2> outline = centred(shape.outline, round);
  for (int attempt = 0; attempt < 40; ++attempt) {
    Pose pose;
    pose.x_mm = 33.0 + uniform(random, -3.0, 3.0);
    pose.tilt_rad = deg_to_rad(uniform(random, -6.0, 6.0));
    // Where each side's contact sits for the object at z = 0 and how high the centre may then
    // go: the pads' heights barely depend on the object's (only through a tilted face's x).
    double lo = -1e9;
    double hi = 1e9;
    std::array<double, 2> contact_z{};
    const std::vector<Point> at_zero = placed(outline, pose.x_mm, 0.0, pose.tilt_rad);
    const double c = std::cos(pose.tilt_rad);
    const double s = std::sin(pose.tilt_rad);
    const double round_z = round.x_mm * s + round.z_mm * c;
    bool fits = true;
    for (int side = 0; side < 2 && fits; ++side) {
      const SideKind kind = side == 0 ? shape.left : shape.right;
      if (kind == SideKind::face) {
        Face f = facing(at_zero, side == 0);
        if (side == 1) f = mirrored(hand, f);
        // Met with the face's middle at 126 mm, about where upright faces are met.
        const double lift = 126.0 - 0.5 * (f.a.z + f.b.z);
        const Face lifted{{f.a.x, f.a.z + lift}, {f.b.x, f.b.z + lift}, f.n};
        const PadContact pc = meet_face(hand, lifted);
        if (!pc.ok) {
          fits = false;
          break;
        }
        const double along_mm = along(lifted, pc.at);
        // The centre's height z_c moves the face by z_c − lift: keep the contact on the face.
        const double z0 = pc.at.z;  // contact height, about the same for any z_c
        contact_z[static_cast<std::size_t>(side)] = z0;
        const double dz_per_along = (lifted.b.z - lifted.a.z) / length(lifted);
        // Contact along the face = along_mm − (z_c − lift)·dz/dalong for a near-upright face.
        const double a_lo = kFaceMargin_mm;
        const double a_hi = length(lifted) - kFaceMargin_mm;
        if (a_hi <= a_lo) {
          fits = false;
          break;
        }
        const double z1 = lift + (along_mm - a_lo) / dz_per_along;
        const double z2 = lift + (along_mm - a_hi) / dz_per_along;
        lo = std::max(lo, std::min(z1, z2));
        hi = std::min(hi, std::max(z1, z2));
      } else {
        // A corner or a round: the pads' surfaces span about 101–131 mm while closing; a corner
        // is met anywhere on them, a round where the pad's normal points at its centre, as
        // cylinders are met from 108 to 126 mm (v1's heights, where every one was grasped).
        double rel = 0.0;
        if (kind == SideKind::vertex) {
          const std::vector<Point> pts = side == 0 ? at_zero : mirrored(hand, at_zero);
          rel = std::min_element(pts.begin(), pts.end(), [](const Point& a, const Point& b) { return a.x < b.x; })->z;
          lo = std::max(lo, 106.0 - rel);
          hi = std::min(hi, 126.0 - rel);
        } else {
          rel = round_z;
          lo = std::max(lo, 108.0 - rel);
          hi = std::min(hi, 126.0 - rel);
        }
        contact_z[static_cast<std::size_t>(side)] = std::numeric_limits<double>::quiet_NaN();
      }
    }
    if (!fits || hi <= lo) continue;
    pose.z_mm = uniform(random, lo, hi);
    // Check the placement itself: both contacts on their faces, the fingers starting clear, the
    // proximal pads clear of the object at the grasp, and above the palm.
    const std::vector<Point> world = placed(outline, pose.x_mm, pose.z_mm, pose.tilt_rad);
    double pinch_sum = 0.0;
    int pinches = 0;
    for (int side = 0; side < 2 && fits; ++side) {
      const std::vector<Point> pts = side == 0 ? world : mirrored(hand, world);
      const double leftmost =
          std::min_element(pts.begin(), pts.end(), [](const Point& a, const Point& b) { return a.x < b.x; })->x;
      if (leftmost < pad_point(hand, hand.params.open_pose.proximal_rad, hand.gamma_rad()).x + 1.5) fits = false;
      const SideKind kind = side == 0 ? shape.left : shape.right;
      double proximal_rad = 0.0;
      if (kind == SideKind::face) {
        const Face f = facing(pts, true);
        const PadContact pc = meet_face(hand, f);
        const double a = pc.ok ? along(f, pc.at) : -1.0;
        if (!pc.ok || a < kFaceMargin_mm - 0.5 || a > length(f) - kFaceMargin_mm + 0.5) fits = false;
        proximal_rad = pc.proximal_rad;
        pinch_sum += pc.at.z;
        ++pinches;
      } else {
        proximal_rad = std::asin(std::clamp(
            (leftmost - pad_point(hand, 0.0, hand.gamma_rad()).x) / hand.geometry.proximal_link_mm, -1.0, 1.0));
      }
      if (fits && !proximal_clear(hand, pts, proximal_rad)) fits = false;
    }
    const double lowest =
        std::min_element(world.begin(), world.end(), [](const Point& a, const Point& b) { return a.z < b.z; })->z;
    if (!fits || lowest < -5.0) continue;
    pose.pinch_above_centre_mm = pinch_sum / pinches - pose.z_mm;
    (void)contact_z;
    return pose;
  }
  return std::nullopt;
}

/// The wide draw's object, its pose included, as scenario TOML; `pinch` gets where the pads meet
/// it relative to its centre (NaN for curved families).
std::string object_toml_wide(Random& random, ObjectFamily family, double& pinch) {
  const Hand hand;
  for (;;) {
    const Shape shape = draw_shape(random, family);
    std::ostringstream s;
    s.precision(10);
    Pose pose;
    if (shape.curved) {
      // As v1 places them: the pads meet a cylinder or an ellipse on the flat part or the arc
      // wherever their normal points at it, from 108 to 126 mm (the pinch height of upright
      // faces, 125–127 mm, less 1–19 mm).
      pose.x_mm = 33.0 + uniform(random, -3.0, 3.0);
      pose.z_mm = uniform(random, 108.0, 126.0);
      pose.tilt_rad = deg_to_rad(uniform(random, -6.0, 6.0));
    } else {
      const std::optional<Pose> p = place(random, hand, shape);
      if (!p) continue;  // no pose fits this shape: draw another
      pose = *p;
    }
    pinch = pose.pinch_above_centre_mm;
    s << shape.keys << "x_mm = " << pose.x_mm << "\nz_mm = " << pose.z_mm
      << "\nangle_deg = " << rad_to_deg(pose.tilt_rad) << "\n";
    return s.str();
  }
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
    case ObjectFamily::polygon: return "polygon";
    case ObjectFamily::d_profile: return "d_profile";
    case ObjectFamily::wedge: return "wedge";
    case ObjectFamily::tall_bar: return "tall_bar";
  }
  return "?";
}

const char* to_string(Draw draw) { return draw == Draw::v1 ? "v1" : "wide"; }

EpisodePlan plan_episode(std::uint64_t seed, int index, Draw draw) {
  std::seed_seq seeds{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                      static_cast<std::uint32_t>(index)};
  Random random(seeds);
  EpisodePlan plan;
  plan.seed = seed;
  plan.index = index;
  plan.draw = draw;
  const int families = draw == Draw::v1 ? kV1ObjectFamilies : kObjectFamilies;
  plan.family = static_cast<ObjectFamily>(uniform_int(random, 0, families - 1));
  const std::string name = std::string(to_string(plan.family)) + "_" + std::to_string(index);
  std::string object;
  if (draw == Draw::v1) {
    object = object_toml_v1(random, plan.family);
    // The hand-over before the weight counted: let go at a 0.3 N touch, never out of patience.
    plan.sim.trial_release = false;
    plan.sim.release_patience_s = std::numeric_limits<double>::infinity();
    plan.pinch_above_centre_mm = std::numeric_limits<double>::quiet_NaN();
  } else {
    object = object_toml_wide(random, plan.family, plan.pinch_above_centre_mm);
    // A person lets go of what they feel the hand carry, and of nothing else.
    plan.sim.release_patience_s = std::numeric_limits<double>::infinity();
    plan.wait_for_release = true;
  }
  const std::string toml = "name = \"" + name + "\"\n[object]\n" + object;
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
    << "°, lowest z " << lowest_z_mm(o);
  // v1's line stays as it was; wide says more about the object.
  if (plan.draw == Draw::wide) {
    if (o.kind == sim::ObjectKind::box) s << ", " << o.width_mm << " × " << o.height_mm << " mm";
    if (o.kind == sim::ObjectKind::prism) s << ", " << o.vertices.size() << " vertices";
    if (!std::isnan(plan.pinch_above_centre_mm))
      s << ", pinched " << plan.pinch_above_centre_mm << " mm above its centre";
  }
  s << "; presses ";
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
