// SPDX-License-Identifier: Apache-2.0
// Telemetry to CSV: the header, rows with arrays split into columns, quoting, and the window of
// `record --seconds`.
#include "telemetry_csv.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <limits>
#include <string>

using namespace sdh::client;

namespace {

std::size_t cells(const std::string& row) {
  return static_cast<std::size_t>(std::count(row.begin(), row.end(), ',')) + 1;
}

/// 2026-03-14 09:26:53.589 UTC, as the system clock counts it.
const std::chrono::system_clock::time_point kReadAt{std::chrono::milliseconds(1773480413589)};

TelemetryRecord at(double time_s) {
  TelemetryRecord r;
  r.time_s = time_s;
  return r;
}

}  // namespace

TEST_CASE("the header names every column, arrays one column per element", "[client][csv]") {
  CHECK(csv_header() ==
        "wall_time_utc,tick,time_s,state,command,event,refusal,grasped,orientation_deg,contact_segment_deg,"
        "pad_force_n_1,pad_force_n_2,grasp_force_n,s_f,s_g,s_g_turn,joint_axis1_deg,joint_axis2_deg,joint_axis5_deg,"
        "joint_axis6_deg,target_axis1_deg,target_axis2_deg,target_axis5_deg,target_axis6_deg,squeeze_mm,queued_steps,"
        "faults,joint_link,tactile_link,joints_age_s,tactile_age_s,contact_along_mm_1,contact_along_mm_2,slip,"
        "slip_distance_mm,grip_raise_n,force_band_min_n,force_band_max_n,orientation_uncertainty_deg,"
        "orientation_trusted\n");
}

TEST_CASE("a full record's row", "[client][csv]") {
  TelemetryRecord r;
  r.tick = 42;
  r.time_s = 12.5;
  r.state = "grasp";
  r.command = "cw";
  r.event = "turn_refused";
  r.refusal = "friction";
  r.grasped = true;
  r.orientation_deg = -14.88;
  r.contact_segment_deg = -9.5;
  r.pad_force_n = {{2.25, 0.0}};
  r.grasp_force_n = 1.125;
  r.s_f = false;
  r.s_g = true;
  r.s_g_turn = false;
  r.joints_deg = {{-10.0, 20.0, 5.0, -2.5}};
  r.targets_deg = {{-9.0, 21.0, 6.0, -1.5}};
  r.squeeze_mm = 1.0;
  r.queued_steps = 3;
  r.faults = std::vector<std::string>{"tactile_stale", "bus_off"};
  r.joint_link = "up";
  r.tactile_link = "bringup";
  r.joints_age_s = 0.002;
  r.tactile_age_s = 0.25;
  r.contact_along_mm = {{12.5, 30.25}};
  r.slip = "slide";
  r.slip_distance_mm = 0.9;
  r.grip_raise_n = 0.5;
  r.force_band_n = {{2.0, 5.0}};
  r.orientation_uncertainty_deg = 0.75;
  r.orientation_trusted = true;
  const std::string row = csv_row(r, kReadAt);
  CHECK(row ==
        "2026-03-14T09:26:53.589Z,42,12.5,grasp,cw,turn_refused,friction,1,-14.88,-9.5,2.25,0,1.125,0,1,0,-10,20,5,"
        "-2.5,-9,21,6,-1.5,1,3,tactile_stale bus_off,up,bringup,0.002,0.25,12.5,30.25,slide,0.9,0.5,2,5,0.75,1\n");
  CHECK(cells(row) == cells(csv_header()));
}

TEST_CASE("absent fields are empty cells, NaN is nan, no faults an empty cell", "[client][csv]") {
  TelemetryRecord r;
  r.tick = 1;
  r.orientation_deg = std::numeric_limits<double>::quiet_NaN();
  r.faults = std::vector<std::string>{};
  const std::string row = csv_row(r, kReadAt);
  CHECK(cells(row) == cells(csv_header()));
  CHECK(row == "2026-03-14T09:26:53.589Z,1,,,,,,,nan,,,,,,,,,,,,,,,,,,,,,,,,,,,,,,,\n");
}

TEST_CASE("the wall-clock cell is UTC with milliseconds, midnight and the turn of a year included", "[client][csv]") {
  CHECK(utc_text(kReadAt) == "2026-03-14T09:26:53.589Z");
  CHECK(utc_text(std::chrono::system_clock::time_point{}) == "1970-01-01T00:00:00.000Z");
  // 2026-12-31 23:59:59.999 and a millisecond later.
  const std::chrono::system_clock::time_point last{std::chrono::milliseconds(1798761599999)};
  CHECK(utc_text(last) == "2026-12-31T23:59:59.999Z");
  CHECK(utc_text(last + std::chrono::milliseconds(1)) == "2027-01-01T00:00:00.000Z");
}

TEST_CASE("cells with separators or quotes are quoted", "[client][csv]") {
  CHECK(csv_cell("plain") == "plain");
  CHECK(csv_cell("") == "");
  CHECK(csv_cell("a,b") == "\"a,b\"");
  CHECK(csv_cell("say \"hi\"") == "\"say \"\"hi\"\"\"");
  CHECK(csv_cell("two\nlines") == "\"two\nlines\"");
  TelemetryRecord r;
  r.state = "odd,state";
  CHECK(csv_row(r, kReadAt).find(",\"odd,state\",") != std::string::npos);
}

TEST_CASE("record --seconds keeps S seconds of daemon time from the first record", "[client][csv]") {
  RecordWindow window(0.25);
  CHECK(window.keeps(at(10.0)));
  CHECK(window.keeps(at(10.1)));
  CHECK(window.keeps(TelemetryRecord{}));  // no time: cannot tell, kept
  CHECK(window.keeps(at(10.2)));
  CHECK_FALSE(window.keeps(at(10.3)));
  CHECK_FALSE(window.keeps(at(10.1)));  // complete stays complete

  RecordWindow unbounded(std::nullopt);
  CHECK(unbounded.keeps(at(0.0)));
  CHECK(unbounded.keeps(at(1e6)));
}
