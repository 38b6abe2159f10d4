// SPDX-License-Identifier: Apache-2.0
#include "sdh/sim/truth.hpp"

#include <cstdio>

namespace sdh::sim {
namespace {

void append(std::string& out, const char* format, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, a);
  out += buf;
}

}  // namespace

std::string truth_json_line(const GroundTruth& t) {
  std::string s = "{";
  append(s, "\"t_s\":%.4f", t.time_s);
  append(s, ",\"x_mm\":%.3f", t.object_x_mm);
  append(s, ",\"z_mm\":%.3f", t.object_z_mm);
  append(s, ",\"angle_rad\":%.5f", t.object_angle_rad);
  s += ",\"released\":";
  s += t.released ? "true" : "false";
  s += ",\"dropped\":";
  s += t.dropped ? "true" : "false";
  append(s, ",\"dropped_at_s\":%.4f", t.dropped_at_s);
  s += ",\"pads\":[";
  for (int i = 0; i < kTruthPads; ++i) {
    const PadTruth& p = t.pads[i];
    if (i > 0) s += ",";
    s += "{\"contact\":";
    s += p.contact ? "true" : "false";
    append(s, ",\"normal_n\":%.4f", p.normal_force_n);
    append(s, ",\"tangential_n\":%.4f", p.tangential_force_n);
    append(s, ",\"x_mm\":%.3f", p.point_x_mm);
    append(s, ",\"z_mm\":%.3f", p.point_z_mm);
    append(s, ",\"along_mm\":%.3f", p.along_mm);
    append(s, ",\"slip_mm_s\":%.3f", p.slip_mm_s);
    append(s, ",\"sustained_n\":%.4f", p.sustained_force_n);
    s += "}";
  }
  s += "]}\n";
  return s;
}

}  // namespace sdh::sim
