// The telemetry record and its JSON line.
#include "telemetry.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <string>
#include <type_traits>

using namespace sdh;
using namespace sdh::daemon;

static_assert(std::is_trivially_copyable_v<Telemetry>, "it crosses threads through an SPSC queue");

TEST_CASE("a tick's telemetry as one JSON line", "[telemetry]") {
  Inputs in;
  in.time_s = 12.5;
  in.joints = {FingerJoints{deg_to_rad(-10.0), deg_to_rad(20.0)}, FingerJoints{deg_to_rad(5.0), deg_to_rad(-2.5)}};
  in.contacts[0] = Contact{.present = true, .force_n = 2.25};
  Outputs out;
  out.state = State::grasp;
  out.command = Command::turn_cw;
  out.refusal = Refusal::friction;
  out.event = Event::turn_refused;
  out.grasp_established = true;
  out.orientation_rad = deg_to_rad(-14.88);
  out.grasp_force_n = 1.125;
  out.targets = in.joints;
  out.squeeze_mm = 1.0;
  const Telemetry t = make_telemetry(42, in, out, 3);
  std::array<char, kMaxJsonBytes> buffer{};
  const std::size_t n = write_json_line(t, buffer);
  REQUIRE(n > 0);
  CHECK(std::string(buffer.data(), n) ==
        "{\"tick\":42,\"time_s\":12.500,\"state\":\"grasp\",\"command\":\"cw\",\"event\":\"turn_refused\","
        "\"refusal\":\"friction\",\"grasped\":true,\"orientation_deg\":-14.880,\"pad_force_n\":[2.250,0.000],"
        "\"grasp_force_n\":1.125,\"s_f\":false,\"s_g\":false,\"joints_deg\":[-10.000,20.000,5.000,-2.500],"
        "\"targets_deg\":[-10.000,20.000,5.000,-2.500],\"squeeze_mm\":1.000,\"queued_steps\":3}\n");
}

TEST_CASE("a buffer too small gives nothing rather than a cut line", "[telemetry]") {
  std::array<char, 40> small{};
  CHECK(write_json_line(Telemetry{}, small) == 0);
}
