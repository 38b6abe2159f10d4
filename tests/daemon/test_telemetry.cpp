// SPDX-License-Identifier: Apache-2.0
// The telemetry record and its JSON line.
#include "telemetry.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <limits>
#include <string>
#include <type_traits>

using namespace sdh;
using namespace sdh::daemon;

static_assert(std::is_trivially_copyable_v<Telemetry>, "it crosses threads through an SPSC queue");

TEST_CASE("a tick's telemetry as one JSON line", "[telemetry]") {
  Inputs in;
  in.time_s = 12.5;
  in.joints = {FingerJoints{deg_to_rad(-10.0), deg_to_rad(20.0)}, FingerJoints{deg_to_rad(5.0), deg_to_rad(-2.5)}};
  in.contacts[0] = Contact{.present = true, .force_n = 2.25, .saturated = 2};
  in.contacts[1] = Contact{.present = false, .saturated = 5};  // no contact: nothing saturated
  Outputs out;
  out.state = State::grasp;
  out.command = Command::turn_cw;
  out.refusal = Refusal::friction;
  out.event = Event::turn_refused;
  out.planned_friction = FrictionCheck{.holds = false};
  out.grasp_established = true;
  out.orientation_rad = deg_to_rad(-14.88);
  out.contact_segment_rad = deg_to_rad(-9.0);
  out.grasp_force_n = 1.125;
  out.targets = in.joints;
  out.squeeze_mm = 1.0;
  out.contact_along_mm = {12.5, 30.25};
  out.slip = SlipReport{.kind = SlipKind::slide,
                        .pad = 1,
                        .distance_mm = 0.9,
                        .speed_mm_s = 4.5,
                        .force_drop_n = 0.1,
                        .along_mm = {-0.8, -0.9}};
  out.grip_raise_n = 0.5;
  out.force_band_n = {6.0, 8.0};
  out.orientation_uncertainty_rad = deg_to_rad(0.75);
  out.orientation_trusted = true;
  Telemetry t = make_telemetry(42, in, out, 3);
  t.pad_scale = {1.4286, 1.0};
  std::array<char, kMaxJsonBytes> buffer{};
  const std::size_t n = write_json_line(t, buffer);
  REQUIRE(n > 0);
  CHECK(std::string(buffer.data(), n) ==
        "{\"tick\":42,\"time_s\":12.500,\"state\":\"grasp\",\"command\":\"cw\",\"event\":\"turn_refused\","
        "\"refusal\":\"friction\",\"grasped\":true,\"orientation_deg\":-14.880,\"contact_segment_deg\":-9.000,\"pad_"
        "force_n\":[2.250,0.000],"
        "\"pad_scale\":[1.429,1.000],\"pad_saturated\":[2,0],"
        "\"grasp_force_n\":1.125,\"s_f\":false,\"s_g\":false,\"s_g_turn\":false,\"joints_deg\":[-10.000,20.000,5.000,-"
        "2.500],"
        "\"targets_deg\":[-10.000,20.000,5.000,-2.500],\"squeeze_mm\":1.000,\"contact_along_mm\":[12.500,30.250],"
        "\"slip\":{\"kind\":\"slide\",\"pad\":1,\"distance_mm\":0.900,\"speed_mm_s\":4.500,\"force_drop_n\":0.100,"
        "\"along_mm\":[-0.800,-0.900]},\"grip_raise_n\":0.500,\"force_band_n\":[6.000,8.000],"
        "\"orientation_uncertainty_deg\":0.750,\"orientation_trusted\":true,\"queued_steps\":3,"
        "\"faults\":[],\"joint_link\":\"down\",\"tactile_link\":\"down\",\"axes\":\"off\",\"after_axes\":\"none\","
        "\"joints_age_s\":0.000,\"tactile_age_s\":0.000,\"joint_exchanges_per_s\":0.000,\"pace\":{\"step\":0,"
        "\"refused\":false,\"taken_s\":null,"
        "\"planned_s\":null,\"sent_s\":null,\"answered_s\":null,\"move_end_s\":null,\"frame_s\":null,"
        "\"ready_s\":null}}\n");
}

TEST_CASE("a turn step's stages in the JSON line", "[telemetry]") {
  Telemetry t;
  t.pace = StepPace{.step = 7,
                    .refused = false,
                    .taken_s = 10.0,
                    .planned_s = 10.01,
                    .sent_s = 10.0105,
                    .answered_s = 10.021,
                    .move_end_s = 10.046,
                    .frame_s = 10.05,
                    .ready_s = StepPace::kNotYet};
  std::array<char, kMaxJsonBytes> buffer{};
  const std::size_t n = write_json_line(t, buffer);
  REQUIRE(n > 0);
  CHECK_THAT(std::string(buffer.data(), n),
             Catch::Matchers::EndsWith(
                 "\"pace\":{\"step\":7,\"refused\":false,\"taken_s\":10.000,\"planned_s\":10.010,\"sent_s\":10.011,"
                 "\"answered_s\":10.021,\"move_end_s\":10.046,\"frame_s\":10.050,\"ready_s\":null}}\n"));
}

TEST_CASE("latched faults, link phases and missing readings in the JSON line", "[telemetry]") {
  Telemetry t;
  t.faults.add(Fault::tactile_stale);
  t.faults.add(Fault::hand_link_timeout);
  t.joint_link = LinkPhase::up;
  t.tactile_link = LinkPhase::bringup;
  t.axes = AxesState::powering;
  t.after_axes = Command::close;
  t.joints_age_s = 0.012;
  t.tactile_age_s = std::numeric_limits<double>::infinity();
  std::array<char, kMaxJsonBytes> buffer{};
  const std::size_t n = write_json_line(t, buffer);
  REQUIRE(n > 0);
  const std::string line(buffer.data(), n);
  CHECK_THAT(line, Catch::Matchers::Contains("\"s_g\":false,\"s_g_turn\":null,"));  // no turn computed
  CHECK_THAT(line, Catch::Matchers::Contains("\"slip\":null,"));                    // no slip seen
  CHECK_THAT(line,
             Catch::Matchers::Contains("\"faults\":[\"hand_link_timeout\",\"tactile_stale\"],\"joint_link\":\"up\","
                                       "\"tactile_link\":\"bringup\",\"axes\":\"powering\",\"after_axes\":\"close\","
                                       "\"joints_age_s\":0.012,\"tactile_age_s\":null,"));
}

TEST_CASE("the longest record fits kMaxJsonBytes", "[telemetry]") {
  Telemetry t;
  t.tick = std::numeric_limits<std::uint64_t>::max();
  for (const Fault fault : kAllFaults) t.faults.add(fault);
  t.time_s = t.orientation_deg = t.grasp_force_n = t.squeeze_mm = -1e15;  // wider ones print as null
  t.pad_force_n.fill(-1e15);
  t.pad_scale.fill(-1e15);
  t.pad_saturated.fill(std::numeric_limits<int>::max());
  t.joints_deg.fill(-1e15);
  t.targets_deg.fill(-1e15);
  t.joints_age_s = t.tactile_age_s = -1e15;
  t.queued_steps = std::numeric_limits<int>::max();
  t.state = State::turn_ccw;
  t.refusal = Refusal::already_grasped;
  t.event = Event::nothing_grasped;
  t.joint_link = t.tactile_link = LinkPhase::bringup;
  t.turn_friction_signal = false;
  t.contact_along_mm.fill(-1e15);
  t.slip = SlipReport{.kind = SlipKind::force_drop,
                      .pad = 1,
                      .distance_mm = -1e15,
                      .speed_mm_s = -1e15,
                      .force_drop_n = -1e15,
                      .along_mm = {-1e15, -1e15}};
  t.grip_raise_n = t.orientation_uncertainty_deg = -1e15;
  t.force_band_n.fill(-1e15);
  t.orientation_trusted = false;
  t.joint_exchanges_per_s = -1e15;
  t.pace = StepPace{.step = std::numeric_limits<std::uint64_t>::max(),
                    .refused = true,
                    .taken_s = -1e15,
                    .planned_s = -1e15,
                    .sent_s = -1e15,
                    .answered_s = -1e15,
                    .move_end_s = -1e15,
                    .frame_s = -1e15,
                    .ready_s = -1e15};
  std::array<char, kMaxJsonBytes> buffer{};
  CHECK(write_json_line(t, buffer) > 0);
}

TEST_CASE("a buffer too small gives nothing rather than a cut line", "[telemetry]") {
  std::array<char, 40> small{};
  CHECK(write_json_line(Telemetry{}, small) == 0);
}
