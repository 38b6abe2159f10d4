// SPDX-License-Identifier: Apache-2.0
#include "sdh/sim/mjcf.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

namespace sdh::sim {
namespace {

constexpr double kM = 0.001;  // mm → m

/// Rotational inertia about y of the object's cross-section, kg·m².
double object_inertia_kg_m2(const ObjectSpec& o) {
  const double m = o.mass_kg;
  switch (o.kind) {
    case ObjectKind::box: return m * (o.width_mm * o.width_mm + o.height_mm * o.height_mm) * kM * kM / 12.0;
    case ObjectKind::cylinder: return 0.5 * m * o.radius_mm * o.radius_mm * kM * kM;
    case ObjectKind::ellipse: return m * (o.width_mm * o.width_mm + o.height_mm * o.height_mm) * kM * kM / 16.0;
    case ObjectKind::prism: {
      // Polygon area moment about the origin (the given centre of mass), scaled to the mass.
      double area = 0.0;
      double second = 0.0;
      const auto& v = o.vertices;
      for (std::size_t i = 0; i < v.size(); ++i) {
        const Vertex2& a = v[i];
        const Vertex2& b = v[(i + 1) % v.size()];
        const double c = a.x_mm * b.z_mm - b.x_mm * a.z_mm;
        area += 0.5 * c;
        second += c *
                  (a.x_mm * a.x_mm + a.x_mm * b.x_mm + b.x_mm * b.x_mm + a.z_mm * a.z_mm + a.z_mm * b.z_mm +
                   b.z_mm * b.z_mm) /
                  12.0;
      }
      return m * second / area * kM * kM;
    }
  }
  return 0.0;
}

void pad_geoms(std::ostringstream& x, int finger, const char* part, const std::vector<PadSegment>& segments,
               double radius_mm, const ObjectSpec& object) {
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const PadSegment& s = segments[k];
    x << "<geom name=\"" << finger_name(finger, part) << "_pad" << k << "\" type=\"capsule\" fromto=\"" << s.x0_mm * kM
      << " 0 " << s.z0_mm * kM << " " << s.x1_mm * kM << " 0 " << s.z1_mm * kM << "\" size=\"" << radius_mm * kM
      << "\" contype=\"1\" conaffinity=\"0\" friction=\"" << object.mu_true
      << " 0.001 0.0001\" rgba=\"0.2 0.2 0.2 1\"/>\n";
  }
}

void finger(std::ostringstream& x, const HandGeometry& hand, int f, const ObjectSpec& object, const ModelTuning& t) {
  const double base_x_m = f == 0 ? 0.0 : hand.base_distance_mm * kM;
  const char* turn = f == 0 ? "1 0 0 0" : "0 0 0 1";  // finger 2: 180° about z
  const auto joint = [&](const char* part) {
    x << "<joint name=\"" << finger_name(f, part) << "\" type=\"hinge\" axis=\"0 1 0\" limited=\"true\" range=\""
      << hand.joint_min_rad << " " << hand.joint_max_rad << "\" armature=\"" << t.armature_kg_m2 << "\"/>\n";
  };
  // A slender link's inertia about its joint end, m·L²/3, about its centre m·L²/12.
  const auto inertial = [&](double mass_kg, double length_mm) {
    const double l = length_mm * kM;
    const double i = mass_kg * l * l / 12.0;
    x << "<inertial pos=\"0 0 " << 0.5 * l << "\" mass=\"" << mass_kg << "\" diaginertia=\"" << i << " " << i << " "
      << 0.1 * i + 1e-7 << "\"/>\n";
  };
  x << "<body name=\"" << finger_name(f, "proximal") << "\" pos=\"" << base_x_m << " 0 0\" quat=\"" << turn << "\">\n";
  joint("proximal");
  inertial(t.proximal_mass_kg, hand.proximal_link_mm);
  pad_geoms(x, f, "proximal", proximal_pad_segments(t.proximal_pad, t.pad_radius_mm), t.pad_radius_mm, object);
  x << "<body name=\"" << finger_name(f, "distal") << "\" pos=\"0 0 " << hand.proximal_link_mm * kM << "\">\n";
  joint("distal");
  inertial(t.distal_mass_kg, hand.distal_link_mm);
  pad_geoms(x, f, "distal", distal_pad_segments(hand.tip_pad, t.arc_segments, t.pad_radius_mm), t.pad_radius_mm,
            object);
  x << "</body>\n</body>\n";
}

void object_geom(std::ostringstream& x, const ObjectSpec& o) {
  const double half_depth_m = 0.5 * o.depth_mm * kM;
  x << "<geom name=\"object\" contype=\"2\" conaffinity=\"1\" friction=\"" << o.mu_true
    << " 0.001 0.0001\" rgba=\"0.7 0.5 0.3 1\" ";
  switch (o.kind) {
    case ObjectKind::box:
      x << "type=\"box\" size=\"" << 0.5 * o.width_mm * kM << " " << half_depth_m << " " << 0.5 * o.height_mm * kM
        << "\"";
      break;
    case ObjectKind::cylinder:
      // MuJoCo's cylinder axis is z; turn it onto y, across the pads.
      x << "type=\"cylinder\" size=\"" << o.radius_mm * kM << " " << half_depth_m << "\" euler=\""
        << std::numbers::pi / 2 << " 0 0\"";
      break;
    case ObjectKind::ellipse:
      x << "type=\"ellipsoid\" size=\"" << 0.5 * o.width_mm * kM << " " << half_depth_m << " " << 0.5 * o.height_mm * kM
        << "\"";
      break;
    case ObjectKind::prism: x << "type=\"mesh\" mesh=\"object\""; break;
  }
  x << "/>\n";
}

}  // namespace

std::string finger_name(int finger, const char* part) { return "f" + std::to_string(finger) + "_" + part; }

std::string make_mjcf(const HandGeometry& hand, const ObjectSpec& object, const ModelTuning& t) {
  std::ostringstream x;
  x.precision(9);
  x << "<mujoco model=\"sdh2_opposed_fingers\">\n"
    << "<compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
    << "<option timestep=\"" << t.timestep_s << "\" gravity=\"0 0 -9.81\" cone=\"elliptic\" impratio=\"" << t.impratio
    << "\" noslip_iterations=\"" << t.noslip_iterations << "\" iterations=\"" << t.solver_iterations << "\"/>\n"
    << "<default><geom solref=\"" << t.contact_timeconst_s << " " << t.contact_dampratio
    << "\" solimp=\"0.95 0.99 0.0005\" condim=\"3\"/></default>\n";
  if (object.kind == ObjectKind::prism) {
    x << "<asset><mesh name=\"object\" vertex=\"";
    for (const Vertex2& v : object.vertices) {
      for (double y : {-0.5 * object.depth_mm, 0.5 * object.depth_mm}) {
        x << v.x_mm * kM << " " << y * kM << " " << v.z_mm * kM << " ";
      }
    }
    x << "\"/></asset>\n";
  }
  x << "<worldbody>\n";
  // The palm, 17 mm below the base joints: where a dropped object ends up.
  x << "<geom name=\"palm\" type=\"plane\" pos=\"" << 0.5 * hand.base_distance_mm * kM
    << " 0 -0.017\" size=\"0.15 0.15 0.01\" contype=\"0\" conaffinity=\"2\"/>\n";
  for (int f = 0; f < 2; ++f) finger(x, hand, f, object, t);
  // The object's joints start at zero with the body at the origin, so qpos is its pose.
  x << "<body name=\"" << kObjectBody << "\">\n"
    << "<joint name=\"" << kObjectJoints[0] << "\" type=\"slide\" axis=\"1 0 0\"/>\n"
    << "<joint name=\"" << kObjectJoints[1] << "\" type=\"slide\" axis=\"0 0 1\"/>\n"
    << "<joint name=\"" << kObjectJoints[2] << "\" type=\"hinge\" axis=\"0 -1 0\"/>\n";
  const double inertia = object_inertia_kg_m2(object);
  x << "<inertial pos=\"0 0 0\" mass=\"" << object.mass_kg << "\" diaginertia=\"" << inertia << " " << inertia << " "
    << inertia << "\"/>\n";
  object_geom(x, object);
  x << "</body>\n</worldbody>\n<actuator>\n";
  // Torque motors: the simulator closes the servo loop itself, with the current limit.
  for (int f = 0; f < 2; ++f) {
    for (const char* part : {"proximal", "distal"}) {
      x << "<motor name=\"" << finger_name(f, part) << "\" joint=\"" << finger_name(f, part) << "\" gear=\"1\"/>\n";
    }
  }
  x << "</actuator>\n</mujoco>\n";
  return x.str();
}

}  // namespace sdh::sim
