// SPDX-License-Identifier: Apache-2.0
// Reading the daemon's watch lines back: every field, absent fields, nulls and garbage.
#include "telemetry_record.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

using namespace sdh::client;
using Catch::Detail::Approx;

namespace {

/// A line as the daemon writes it (src/daemon/telemetry.cpp), with the fields the README adds.
const std::string kFullLine =
    "{\"tick\":42,\"time_s\":12.500,\"state\":\"grasp\",\"command\":\"cw\",\"event\":\"turn_refused\","
    "\"refusal\":\"friction\",\"grasped\":true,\"orientation_deg\":-14.880,\"pad_force_n\":[2.250,0.000],"
    "\"grasp_force_n\":1.125,\"s_f\":false,\"s_g\":true,\"s_g_turn\":false,\"joints_deg\":[-10.000,20.000,5.000,-2.500]"
    ","
    "\"targets_deg\":[-9.000,21.000,6.000,-1.500],\"squeeze_mm\":1.000,\"queued_steps\":3,"
    "\"faults\":[\"tactile_stale\",\"bus_off\"],\"joint_link\":\"up\",\"tactile_link\":\"bringup\","
    "\"joints_age_s\":0.002,\"tactile_age_s\":0.250,\"contact_along_mm\":[12.500,30.250],"
    "\"slip\":{\"kind\":\"slide\",\"pad\":1,\"distance_mm\":0.900,\"speed_mm_s\":4.500,\"force_drop_n\":0.100,"
    "\"along_mm\":[-0.800,-0.900]},\"grip_raise_n\":0.500,\"force_band_n\":[2.000,5.000],\"orientation_uncertainty_"
    "deg\":0.750,"
    "\"orientation_trusted\":true}";

}  // namespace

TEST_CASE("every field of a watch line", "[client][telemetry]") {
  const TelemetryParse p = parse_telemetry_line(kFullLine);
  REQUIRE(p.record);
  CHECK(p.error.empty());
  const TelemetryRecord& r = *p.record;
  CHECK(r.tick == 42u);
  CHECK(*r.time_s == Approx(12.5));
  CHECK(r.state == "grasp");
  CHECK(r.command == "cw");
  CHECK(r.event == "turn_refused");
  CHECK(r.refusal == "friction");
  CHECK(r.grasped == true);
  CHECK(*r.orientation_deg == Approx(-14.88));
  REQUIRE(r.pad_force_n);
  CHECK((*r.pad_force_n)[0] == Approx(2.25));
  CHECK((*r.pad_force_n)[1] == Approx(0.0));
  CHECK(*r.grasp_force_n == Approx(1.125));
  CHECK(r.s_f == false);
  CHECK(r.s_g == true);
  CHECK(r.s_g_turn == false);
  REQUIRE(r.joints_deg);
  CHECK((*r.joints_deg)[1] == Approx(20.0));
  CHECK((*r.joints_deg)[3] == Approx(-2.5));
  REQUIRE(r.targets_deg);
  CHECK((*r.targets_deg)[0] == Approx(-9.0));
  CHECK(*r.squeeze_mm == Approx(1.0));
  CHECK(r.queued_steps == 3u);
  CHECK(r.faults == std::vector<std::string>{"tactile_stale", "bus_off"});
  CHECK(r.joint_link == "up");
  CHECK(r.tactile_link == "bringup");
  CHECK(*r.joints_age_s == Approx(0.002));
  CHECK(*r.tactile_age_s == Approx(0.25));
  REQUIRE(r.contact_along_mm);
  CHECK((*r.contact_along_mm)[1] == Approx(30.25));
  CHECK(r.slip == "slide");
  CHECK(*r.slip_distance_mm == Approx(0.9));
  CHECK(*r.grip_raise_n == Approx(0.5));
  REQUIRE(r.force_band_n);
  CHECK((*r.force_band_n)[0] == Approx(2.0));
  CHECK((*r.force_band_n)[1] == Approx(5.0));
  CHECK(*r.orientation_uncertainty_deg == Approx(0.75));
  CHECK(r.orientation_trusted == true);
}

TEST_CASE("a tick without a slip has slip null: no kind, no distance", "[client][telemetry]") {
  const TelemetryParse p = parse_telemetry_line("{\"tick\":7,\"slip\":null}");
  REQUIRE(p.record);
  CHECK_FALSE(p.record->slip);
  CHECK_FALSE(p.record->slip_distance_mm);
  const TelemetryParse bad = parse_telemetry_line("{\"tick\":7,\"slip\":{\"distance_mm\":1.0}}");
  CHECK_FALSE(bad.record);
  CHECK(bad.error == "field 'slip': expected a kind");
  const TelemetryParse wrong = parse_telemetry_line("{\"tick\":7,\"slip\":{\"kind\":3}}");
  CHECK(wrong.error == "field 'slip': field 'kind': expected a string");
}

TEST_CASE("absent fields stay absent, unknown fields are ignored", "[client][telemetry]") {
  const TelemetryParse p = parse_telemetry_line("{\"tick\":7,\"state\":\"init\",\"future_field\":[1,2,{}]}");
  REQUIRE(p.record);
  CHECK(p.record->tick == 7u);
  CHECK(p.record->state == "init");
  CHECK_FALSE(p.record->time_s);
  CHECK_FALSE(p.record->faults);
  CHECK_FALSE(p.record->joints_deg);
  CHECK_FALSE(p.record->joint_link);
  CHECK(parse_telemetry_line("{}").record);
}

TEST_CASE("a null number reads as NaN", "[client][telemetry]") {
  const TelemetryParse p = parse_telemetry_line("{\"orientation_deg\":null,\"joints_deg\":[1,null,3,4]}");
  REQUIRE(p.record);
  CHECK(std::isnan(*p.record->orientation_deg));
  CHECK(std::isnan((*p.record->joints_deg)[1]));
  CHECK((*p.record->joints_deg)[2] == Approx(3.0));
}

TEST_CASE("garbage and wrong types give an error naming what was wrong", "[client][telemetry]") {
  const auto error_of = [](const std::string& line) {
    const TelemetryParse p = parse_telemetry_line(line);
    CHECK_FALSE(p.record);
    return p.error;
  };
  CHECK(error_of("{\"tick\":1,") == "not JSON");
  CHECK(error_of("{tick}") == "not JSON");
  CHECK(error_of("") == "not JSON");
  CHECK(error_of("[1,2]") == "not a JSON object");
  CHECK(error_of("{\"tick\":-1}") == "field 'tick': expected a count (an integer of 0 or more)");
  CHECK(error_of("{\"tick\":1.5}") == "field 'tick': expected a count (an integer of 0 or more)");
  CHECK(error_of("{\"time_s\":\"12\"}") == "field 'time_s': expected a number");
  CHECK(error_of("{\"state\":3}") == "field 'state': expected a string");
  CHECK(error_of("{\"grasped\":1}") == "field 'grasped': expected true or false");
  CHECK(error_of("{\"pad_force_n\":[1]}") == "field 'pad_force_n': expected an array of 2 numbers");
  CHECK(error_of("{\"joints_deg\":[1,2,3,\"4\"]}") == "field 'joints_deg': expected an array of 4 numbers");
  CHECK(error_of("{\"targets_deg\":5}") == "field 'targets_deg': expected an array of 4 numbers");
  CHECK(error_of("{\"faults\":\"bus_off\"}") == "field 'faults': expected an array of names");
  CHECK(error_of("{\"faults\":[3]}") == "field 'faults': expected an array of names");
  CHECK(error_of("{\"queued_steps\":null}") == "field 'queued_steps': expected a count (an integer of 0 or more)");
  // The first bad field is the one named.
  CHECK(error_of("{\"tick\":\"x\",\"state\":3}") == "field 'tick': expected a count (an integer of 0 or more)");
}

TEST_CASE("s_g_turn is absent when null (no turn planned that tick) and refused when not a flag",
          "[client][telemetry]") {
  const TelemetryParse none = parse_telemetry_line("{\"tick\":7,\"s_g_turn\":null}");
  REQUIRE(none.record);
  CHECK_FALSE(none.record->s_g_turn);
  const TelemetryParse held = parse_telemetry_line("{\"tick\":8,\"s_g_turn\":true}");
  REQUIRE(held.record);
  CHECK(held.record->s_g_turn == true);
  const TelemetryParse bad = parse_telemetry_line("{\"tick\":9,\"s_g_turn\":1}");
  CHECK_FALSE(bad.record);
  CHECK(bad.error == "field 's_g_turn': expected true or false");
}
