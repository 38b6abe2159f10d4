// SPDX-License-Identifier: Apache-2.0
// The daemon's configuration file: the shipped file is the defaults, and every bad value is
// refused with its place and reason.
#include "config.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <string>

using namespace sdh;
using namespace sdh::daemon;
using Catch::Detail::Approx;

TEST_CASE("the shipped configuration file is the built-in defaults", "[config]") {
  const ConfigResult r = load_config(SDH_CONFIG_DIR "/sdh-teleopd.toml");
  INFO(r.error);
  REQUIRE(r.config);
  const DaemonConfig& c = *r.config;
  const DaemonConfig d{};
  CHECK(c.joints.interface == d.joints.interface);
  CHECK(c.joints.can_ids.host_to_hand == 0x02A);
  CHECK(c.joints.can_ids.hand_to_host == 0x02B);
  CHECK(c.tactile.can_ids.host_to_hand == 0x02C);
  CHECK(c.joints.port == 23);
  CHECK(c.tactile.port == 13000);
  // A real hand's wiring: joints on can0, the DSACON32m on RS-232 at its 115200 baud.
  CHECK(c.joints.transport == Transport::can);
  CHECK(c.joints.interface == "can0");
  CHECK(c.tactile.transport == Transport::serial);
  CHECK(c.tactile.transport == d.tactile.transport);
  CHECK(c.tactile.baud == 115200);
  CHECK(c.joints.baud == d.joints.baud);
  CHECK(c.joints.device.empty());
  // The one key without a default: the file names a placeholder of the form to use.
  CHECK(d.tactile.device.empty());
  CHECK(c.tactile.device.rfind("/dev/serial/by-id/", 0) == 0);
  CHECK(c.joints.bitrate == 1'000'000);
  CHECK(c.joints.bitrate == d.joints.bitrate);
  CHECK(c.joints.bitrate_check == BitrateCheck::refuse);
  CHECK(c.joints.bitrate_check == d.joints.bitrate_check);
  CHECK(c.loop_rate_hz == d.loop_rate_hz);
  CHECK(c.realtime.mode == d.realtime.mode);
  CHECK(c.realtime.heap_reserve_bytes == d.realtime.heap_reserve_bytes);
  const ManipulationParams &p = c.core.params, &q = d.core.params;
  CHECK(p.desired_force_n == q.desired_force_n);
  CHECK(p.force_band.min_n == q.force_band.min_n);
  CHECK(p.force_band.max_n == q.force_band.max_n);
  CHECK(p.turn_step_rad == Approx(q.turn_step_rad));
  CHECK(p.open_pose.proximal_rad == Approx(q.open_pose.proximal_rad));
  CHECK(p.closed_pose.distal_rad == Approx(q.closed_pose.distal_rad));
  CHECK(p.close_speed_rad_s == Approx(q.close_speed_rad_s));
  CHECK(p.settle_tolerance_rad == Approx(q.settle_tolerance_rad));
  CHECK(p.regulation_interval_s == q.regulation_interval_s);
  CHECK(p.pad_tip_margin_mm == q.pad_tip_margin_mm);
  CHECK(p.pad_joint_margin_mm == q.pad_joint_margin_mm);
  CHECK(p.slip.creep_mm == q.slip.creep_mm);
  CHECK(p.slip.force_drop_fraction == q.slip.force_drop_fraction);
  CHECK(p.slip.rolling_mm == q.slip.rolling_mm);
  CHECK(p.slip_quiet_s == q.slip_quiet_s);
  CHECK(p.grip_step_n == q.grip_step_n);
  CHECK(p.max_grip_force_n == q.max_grip_force_n);
  CHECK(p.carry_force_n == q.carry_force_n);
  CHECK(p.uncertainty_per_turn == q.uncertainty_per_turn);
  CHECK(p.uncertainty_per_turn_at_cone_edge == q.uncertainty_per_turn_at_cone_edge);
  CHECK(p.uncertainty_per_friction_refusal == q.uncertainty_per_friction_refusal);
  CHECK(p.uncertainty_per_slip_mm_rad == Approx(q.uncertainty_per_slip_mm_rad));
  CHECK(p.trusted_uncertainty_rad == Approx(q.trusted_uncertainty_rad));
  CHECK(c.core.tactile.pressure_n_per_mm2_per_count ==
        Approx(d.core.tactile.pressure_n_per_mm2_per_count).epsilon(1e-5));
  CHECK(c.core.tactile.contact_threshold == d.core.tactile.contact_threshold);
  CHECK(c.pad_scale == d.pad_scale);
  CHECK(d.pad_scale == std::array<double, 2>{1.0, 1.0});
  CHECK(c.controller_threshold == d.controller_threshold);
  CHECK(d.controller_threshold <= d.core.tactile.contact_threshold);
  CHECK(c.socket_path == d.socket_path);
  CHECK(c.max_queued_steps == d.max_queued_steps);
  CHECK(c.recorder_seconds == d.recorder_seconds);
  CHECK(c.recorder_directory == d.recorder_directory);
  CHECK(c.recorder_max_files == d.recorder_max_files);
}

TEST_CASE("a file that names the tactile port is the defaults otherwise, and single keys override them", "[config]") {
  // Serial is the tactile link's default, and its port has none: a file must name it, or
  // choose another transport.
  CHECK(parse_config("", "empty.toml").error ==
        "empty.toml: links.tactile.device: must be given with transport = \"serial\" (the tactile link's default): "
        "the port, e.g. /dev/serial/by-id/...; or set transport = \"can\" or \"tcp\"");
  const ConfigResult port_only = parse_config("[links.tactile]\ndevice = \"/dev/ttyUSB0\"\n", "port.toml");
  REQUIRE(port_only.config);
  CHECK(port_only.config->tactile.transport == Transport::serial);
  CHECK(port_only.config->tactile.baud == 115200);
  CHECK(port_only.config->joints.transport == Transport::can);
  const ConfigResult r = parse_config(
      "[links.joints]\ntransport = \"tcp\"\nhost = \"10.0.0.7\"\n[links.tactile]\ntransport = \"can\"\n"
      "[params]\nfriction_coefficient = 0.3\nturn_step_deg = 0.5\n[realtime]\nmode = \"ignore\"\n",
      "some.toml");
  INFO(r.error);
  REQUIRE(r.config);
  CHECK(r.config->joints.transport == Transport::tcp);
  CHECK(r.config->joints.host == "10.0.0.7");
  CHECK(r.config->core.params.friction_coefficient == 0.3);
  CHECK(r.config->core.params.turn_step_rad == Approx(deg_to_rad(0.5)));
  CHECK(r.config->realtime.mode == rt::RealtimeMode::ignore);
  CHECK(r.config->tactile.transport == Transport::can);
}

TEST_CASE("the tactile link on serial takes its device, and its baud or the DSACON32m's 115200", "[config]") {
  const ConfigResult r = parse_config(
      "[links.tactile]\ntransport = \"serial\"\ndevice = \"/dev/serial/by-id/usb-FTDI_FT1234AB-if00-port0\"\n",
      "serial.toml");
  INFO(r.error);
  REQUIRE(r.config);
  CHECK(r.config->tactile.transport == Transport::serial);
  CHECK(r.config->tactile.device == "/dev/serial/by-id/usb-FTDI_FT1234AB-if00-port0");
  CHECK(r.config->tactile.baud == 115200);
  CHECK(r.config->joints.transport == Transport::can);
  const ConfigResult slow =
      parse_config("[links.tactile]\ntransport = \"serial\"\ndevice = \"/dev/ttyUSB1\"\nbaud = 57600\n", "slow.toml");
  REQUIRE(slow.config);
  CHECK(slow.config->tactile.baud == 57600);
}

TEST_CASE("the joint link on serial takes its device, and its baud or the SDH2's 115200", "[config]") {
  // On RS-232 the SDH2's binary messages carry a CRC16, which the joint link writes and checks.
  const ConfigResult r = parse_config(
      "[links.joints]\ntransport = \"serial\"\ndevice = \"/dev/serial/by-id/usb-FTDI_FT5678CD-if00-port0\"\n"
      "[links.tactile]\ntransport = \"serial\"\ndevice = \"/dev/serial/by-id/usb-FTDI_FT1234AB-if00-port0\"\n",
      "serial.toml");
  INFO(r.error);
  REQUIRE(r.config);
  CHECK(r.config->joints.transport == Transport::serial);
  CHECK(r.config->joints.device == "/dev/serial/by-id/usb-FTDI_FT5678CD-if00-port0");
  CHECK(r.config->joints.baud == 115200);
  CHECK(r.config->tactile.transport == Transport::serial);
  const ConfigResult slow = parse_config(
      "[links.joints]\ntransport = \"serial\"\ndevice = \"/dev/ttyUSB0\"\nbaud = 57600\n[links.tactile]\n"
      "transport = \"can\"\n",
      "slow.toml");
  INFO(slow.error);
  REQUIRE(slow.config);
  CHECK(slow.config->joints.baud == 57600);
  // A device named for a joint link on CAN is kept and not used, as for the tactile link.
  const ConfigResult unused =
      parse_config("[links.joints]\ndevice = \"/dev/ttyUSB0\"\n[links.tactile]\ntransport = \"can\"\n", "can.toml");
  INFO(unused.error);
  REQUIRE(unused.config);
  CHECK(unused.config->joints.transport == Transport::can);
}

TEST_CASE("each bad value is refused with file, line, key and reason", "[config]") {
  const struct {
    const char* text;
    const char* expected;
  } cases[] = {
      {"[params]\ndesird_force_n = 2.0\n", "bad.toml:2:1: params.desird_force_n: is not a known setting"},
      {"[params]\ndesired_force_n = \"two\"\n", "bad.toml:2:19: params.desired_force_n: must be a number"},
      {"[params]\ndesired_force_n = -2.0\n", "bad.toml:2:19: params.desired_force_n: must be from 0.2 to 10 (got -2)"},
      {"[params]\nturn_step_deg = 7\n", "params.turn_step_deg: must be in (0, 5] (got 7)"},
      {"[params]\nopen_pose_deg = [10]\n", "params.open_pose_deg: must be [proximal_deg, distal_deg]"},
      {"[params]\nclosed_pose_deg = [10, 95]\n", "params.closed_pose_deg: angles must be within ±90 degrees"},
      {"[links.joints]\ntransport = \"rs232\"\n",
       "links.joints.transport: must be one of \"can\", \"tcp\", \"serial\""},
      {"[links.tactile]\ntransport = \"serial\"\n",
       "bad.toml:1:1: links.tactile.device: must be given with transport = \"serial\" (the tactile link's default): "
       "the port, e.g. /dev/serial/by-id/...; or set transport = \"can\" or \"tcp\""},
      {"[links.tactile]\ntransport = \"serial\"\ndevice = \"/dev/ttyUSB0\"\nbaud = 115201\n",
       "bad.toml:4:8: links.tactile.baud: must be one of 9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600 "
       "(got 115201)"},
      {"[links.tactile]\nbaud = 0\n", "links.tactile.baud: must be from 1 to 4000000 (got 0)"},
      {"[links.tactile]\nbaud = \"fast\"\n", "links.tactile.baud: must be an integer"},
      {"[links.tactile]\ndevice = \"\"\n", "links.tactile.device: must not be empty"},
      {"[links.tactile]\ndevise = \"/dev/ttyUSB0\"\n", "links.tactile.devise: is not a known setting"},
      {"[links.tactile]\ntransport = \"can\"\n[links.joints]\ntransport = \"serial\"\n",
       "bad.toml:3:1: links.joints.device: must be given with transport = \"serial\": the SDH2's RS-232 port, e.g. "
       "/dev/serial/by-id/..."},
      {"[links.joints]\ntransport = \"serial\"\ndevice = \"/dev/ttyUSB0\"\nbaud = 100000\n",
       "bad.toml:4:8: links.joints.baud: must be one of 9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600 "
       "(got 100000)"},
      {"[links.joints]\ndevise = \"/dev/ttyUSB0\"\n", "links.joints.devise: is not a known setting"},
      {"[links.joints]\nbitrate = 1000\n",
       "bad.toml:2:11: links.joints.bitrate: must be one the SDH2 can be set to: 1000000, 800000, 500000, 250000, "
       "125000, 100000, 50000, 20000, 10000 (got 1000)"},
      {"[links.joints]\nbitrate = 2000000\n", "links.joints.bitrate: must be from 1 to 1000000 (got 2000000)"},
      {"[links.joints]\nbitrate = \"1M\"\n", "links.joints.bitrate: must be an integer"},
      {"[links.joints]\nbitrate_check = \"strict\"\n",
       "bad.toml:2:17: links.joints.bitrate_check: must be one of \"refuse\", \"warn\", \"off\""},
      {"[links.tactile]\nbitrate_check = \"warn\"\n", "links.tactile.bitrate_check: is not a known setting"},
      {"[links.joints]\nhost_to_hand_id = 0x800\n", "links.joints.host_to_hand_id: must be from 0 to 2047 (got 2048)"},
      {"[links.tactile]\nhost_to_hand_id = 0x02D\n", "links.tactile.hand_to_host_id: must differ from host_to_hand_id"},
      {"[links.joints]\nport = 0\n", "links.joints.port: must be from 1 to 65535 (got 0)"},
      {"[loop]\nrate_hz = 5\n", "loop.rate_hz: must be from 10 to 1000 (got 5)"},
      {"[realtime]\npriority = 1.5\n", "realtime.priority: must be an integer"},
      {"[realtime]\nmode = \"always\"\n", "realtime.mode: must be one of"},
      {"[socket]\npath = \"\"\n", "socket.path: must not be empty"},
      {"loop = 3\n", "bad.toml:1:8: loop: must be a table"},
      {"[sockets]\npath = \"/tmp/x\"\n", "sockets: is not a known setting"},
      {"[params]\nmin_force_n = 2.5\n", "bad.toml: params.min_force_n must be > 0 and below params.desired_force_n"},
      {"[params]\nlost_force_n = 1.6\n", "params.lost_force_n must be >= 0 and below params.min_force_n"},
      {"[faults]\njoint_link_timeout_s = 0.15\n",
       "bad.toml:2:24: faults.joint_link_timeout_s: must be above 0.15 s, what the joint link takes on CAN and TCP to "
       "recover from one lost reply"},
      // RS-232 drains 0.5 s after a resync where CAN and TCP drain 50 ms (joint_exchange.hpp).
      {"[links.joints]\ntransport = \"serial\"\ndevice = \"/dev/ttyUSB1\"\n[faults]\njoint_link_timeout_s = 0.5\n",
       "bad.toml:5:24: faults.joint_link_timeout_s: must be above 0.6 s, what the joint link takes on RS-232 to "
       "recover "
       "from one lost reply"},
      {"[faults]\ntactile_stale_s = 0.05\n",
       "bad.toml:2:19: faults.tactile_stale_s: must be above 0.0666667 s, two of the tactile controller's frame "
       "intervals"},
      {"[tactile]\npad_scale = 1.2\n", "bad.toml:2:13: tactile.pad_scale: must be [finger_0, finger_2], two numbers"},
      {"[tactile]\npad_scale = [1.2]\n", "tactile.pad_scale: must be [finger_0, finger_2], two numbers"},
      {"[tactile]\npad_scale = [1.2, 1.0, 1.0]\n", "tactile.pad_scale: must be [finger_0, finger_2], two numbers"},
      {"[tactile]\npad_scale = [1.2, \"one\"]\n", "tactile.pad_scale: must be [finger_0, finger_2], two numbers"},
      {"[tactile]\npad_scale = [1.2, 0.2]\n",
       "bad.toml:2:19: tactile.pad_scale: each must be from 0.25 to 4 (got 0.2)"},
      {"[tactile]\npad_scale = [4.5, 1.0]\n", "tactile.pad_scale: each must be from 0.25 to 4 (got 4.5)"},
      {"[tactile]\npad_scale = [-1, 1.0]\n", "tactile.pad_scale: each must be from 0.25 to 4 (got -1)"},
      {"[tactile]\npad_scales = [1.0, 1.0]\n", "tactile.pad_scales: is not a known setting"},
      {"[params\n", "bad.toml:1:"},
  };
  for (const auto& c : cases) {
    // The tactile port has no default: named after the case's own lines (whose places the
    // messages give) unless the case is about that link.
    std::string text = c.text;
    if (text.find("[links.tactile]") == std::string::npos) text += "\n[links.tactile]\ndevice = \"/dev/ttyUSB0\"\n";
    const ConfigResult r = parse_config(text, "bad.toml");
    INFO(text << " -> " << r.error);
    CHECK_FALSE(r.config);
    CHECK(r.error.find(c.expected) != std::string::npos);
  }
}

TEST_CASE("the joint link's bitrate and its check are read", "[config]") {
  const ConfigResult r = parse_config(
      "[links.joints]\nbitrate = 500000\nbitrate_check = \"warn\"\n[links.tactile]\ndevice = \"/dev/ttyUSB0\"\n",
      "some.toml");
  INFO(r.error);
  REQUIRE(r.config);
  CHECK(r.config->joints.bitrate == 500'000);
  CHECK(r.config->joints.bitrate_check == BitrateCheck::warn);
  const ConfigResult off = parse_config(
      "[links.joints]\nbitrate_check = \"off\"\n[links.tactile]\ndevice = \"/dev/ttyUSB0\"\n", "some.toml");
  REQUIRE(off.config);
  CHECK(off.config->joints.bitrate_check == BitrateCheck::off);
}

TEST_CASE("each pad's force scale is read, integers too, the bounds included", "[config]") {
  const ConfigResult r =
      parse_config("[tactile]\npad_scale = [1.4286, 0.8]\n[links.tactile]\ndevice = \"/dev/ttyUSB0\"\n", "some.toml");
  INFO(r.error);
  REQUIRE(r.config);
  CHECK(r.config->pad_scale == std::array<double, 2>{1.4286, 0.8});
  const ConfigResult bounds =
      parse_config("[tactile]\npad_scale = [4, 0.25]\n[links.tactile]\ndevice = \"/dev/ttyUSB0\"\n", "some.toml");
  INFO(bounds.error);
  REQUIRE(bounds.config);
  CHECK(bounds.config->pad_scale == std::array<double, 2>{4.0, 0.25});
}

TEST_CASE("a file that cannot be read is named", "[config]") {
  const ConfigResult r = load_config("/nonexistent/sdh-teleopd.toml");
  CHECK_FALSE(r.config);
  CHECK(r.error == "/nonexistent/sdh-teleopd.toml: cannot read the configuration file (No such file or directory)");
}

namespace {

/// The text with the tactile port the tests do not care about, parsed.
ConfigResult parse(std::string text) {
  if (text.find("[links.tactile]") == std::string::npos) text += "\n[links.tactile]\ndevice = \"/dev/ttyUSB0\"\n";
  return parse_config(text, "bad.toml");
}

}  // namespace

TEST_CASE("every safety value has a lower and an upper bound, each named with its place", "[config]") {
  const struct {
    const char* text;
    const char* expected;
  } cases[] = {
      {"[params]\nfriction_coefficient = 100\n",
       "bad.toml:2:24: params.friction_coefficient: must be from 0.05 to 1 (got 100)"},
      {"[params]\nfriction_coefficient = 0.01\n", "params.friction_coefficient: must be from 0.05 to 1 (got 0.01)"},
      {"[params]\nmax_input_age_s = 1000\n",
       "bad.toml:2:19: params.max_input_age_s: must be from 0.05 to 5 (got 1000)"},
      {"[params]\nmax_input_age_s = 0.01\n", "params.max_input_age_s: must be from 0.05 to 5 (got 0.01)"},
      {"[params]\nlost_after_s = 0\n", "bad.toml:2:16: params.lost_after_s: must be from 0.1 to 2 (got 0)"},
      {"[params]\nlost_after_s = 30\n", "params.lost_after_s: must be from 0.1 to 2 (got 30)"},
      {"[params]\nlost_force_n = 0\n", "params.lost_force_n: must be from 0.05 to 10 (got 0)"},
      {"[faults]\njoint_link_timeout_s = 1e9\n",
       "bad.toml:2:24: faults.joint_link_timeout_s: must be in (0, 5] (got 1e+09)"},
      {"[faults]\ntactile_stale_s = 1e9\n", "faults.tactile_stale_s: must be in (0, 5] (got 1e+09)"},
      {"[params]\ndesired_force_n = 50\n", "params.desired_force_n: must be from 0.2 to 10 (got 50)"},
      {"[params]\nmax_force_n = 40\n", "params.max_force_n: must be from 0.3 to 15 (got 40)"},
      {"[params]\nmax_grip_force_n = 100\n", "params.max_grip_force_n: must be from 0.3 to 20 (got 100)"},
      {"[params]\ncarry_force_n = 30\n", "params.carry_force_n: must be from 0 to 20 (got 30)"},
      {"[params]\nmax_squeeze_mm = 40\n", "params.max_squeeze_mm: must be in (0, 15] (got 40)"},
      {"[params]\nclose_timeout_s = 1e6\n", "params.close_timeout_s: must be in (0, 60] (got 1e+06)"},
      {"[params]\nmove_timeout_s = 100\n", "params.move_timeout_s: must be in (0, 10] (got 100)"},
      {"[params]\ndistance_step_mm = 20\n", "params.distance_step_mm: must be in (0, 5] (got 20)"},
      {"[socket]\nidle_timeout_s = 1\n", "bad.toml:2:18: socket.idle_timeout_s: must be from 5 to 3600 (got 1)"},
      {"[socket]\nmax_clients = 0\n", "socket.max_clients: must be from 1 to 1024 (got 0)"},
      {"[socket]\nmax_accepts_per_s = 1e6\n", "socket.max_accepts_per_s: must be from 1 to 1000 (got 1e+06)"},
      {"[socket]\ncontrol_slots = 0\n", "bad.toml:2:17: socket.control_slots: must be from 1 to 64 (got 0)"},
      {"[socket]\ncontrol_slots = 65\n", "socket.control_slots: must be from 1 to 64 (got 65)"},
      {"[socket]\ncontrol_idle_timeout_s = 0.5\n", "socket.control_idle_timeout_s: must be from 1 to 600 (got 0.5)"},
      {"[socket]\ncontrol_idle_timeout_s = 601\n", "socket.control_idle_timeout_s: must be from 1 to 600 (got 601)"},
      {"[socket]\nmax_pending_replies = 0\n", "socket.max_pending_replies: must be from 1 to 1000 (got 0)"},
      {"[socket]\nmax_pending_replies = 1001\n", "socket.max_pending_replies: must be from 1 to 1000 (got 1001)"},
      {"[socket]\nmax_requests_in_flight = 1\n", "socket.max_requests_in_flight: must be from 2 to 64 (got 1)"},
      {"[socket]\nmax_requests_in_flight = 65\n", "socket.max_requests_in_flight: must be from 2 to 64 (got 65)"},
      {"[socket]\nstop_open_reserve = 0\n", "socket.stop_open_reserve: must be from 1 to 63 (got 0)"},
      {"[socket]\nstop_open_reserve = 64\n", "socket.stop_open_reserve: must be from 1 to 63 (got 64)"},
      {"[socket]\nlog_lines_per_window = 0\n", "socket.log_lines_per_window: must be from 1 to 10000 (got 0)"},
      {"[socket]\nlog_window_s = 0.5\n", "socket.log_window_s: must be from 1 to 3600 (got 0.5)"},
      {"[socket]\nlog_window_s = 3601\n", "socket.log_window_s: must be from 1 to 3600 (got 3601)"},
      {"[recorder]\nseconds = 0.5\n", "bad.toml:2:11: recorder.seconds: must be from 1 to 60 (got 0.5)"},
      {"[recorder]\nseconds = 3600\n", "recorder.seconds: must be from 1 to 60 (got 3600)"},
      {"[recorder]\nmax_files = 0\n", "recorder.max_files: must be from 1 to 1000 (got 0)"},
      {"[recorder]\nmax_files = 100000\n", "recorder.max_files: must be from 1 to 1000 (got 100000)"},
      {"[recorder]\ndirectory = \"flight\"\n", "recorder.directory: must be an absolute path (got \"flight\")"},
      {"[recorder]\ndirectory = \"\"\n", "recorder.directory: must not be empty"},
      {"[tactile]\ncontroller_threshold = 4096\n",
       "bad.toml:2:24: tactile.controller_threshold: must be from 0 to 4095 (got 4096)"},
      {"[tactile]\ncontroller_threshold = -1\n", "tactile.controller_threshold: must be from 0 to 4095 (got -1)"},
  };
  for (const auto& c : cases) {
    const ConfigResult r = parse(c.text);
    INFO(c.text << " -> " << r.error);
    CHECK_FALSE(r.config);
    CHECK(r.error.find(c.expected) != std::string::npos);
  }
  // The bounds themselves are taken.
  const ConfigResult edges = parse(
      "[params]\nfriction_coefficient = 1\nlost_after_s = 0.1\nmax_input_age_s = 1.0\n"
      "[faults]\njoint_link_timeout_s = 5\ntactile_stale_s = 5\n[socket]\nidle_timeout_s = 5\nmax_clients = 1\n"
      "control_slots = 64\ncontrol_idle_timeout_s = 1\nmax_pending_replies = 1000\nmax_requests_in_flight = 64\n"
      "stop_open_reserve = 63\nlog_lines_per_window = 1\nlog_window_s = 3600\n"
      "[recorder]\nseconds = 60\nmax_files = 1\n");
  INFO(edges.error);
  CHECK(edges.config);
}

TEST_CASE("what no single key can say is cross-checked, with the place of the key", "[config]") {
  const struct {
    const char* text;
    const char* expected;
  } cases[] = {
      {"[params]\nopen_pose_deg = [12.0, -2.0]\nclosed_pose_deg = [-15.0, 25.0]\n",
       "bad.toml:3:19: params.closed_pose_deg: must put the fingertips closer together than open_pose_deg, by 5 mm at "
       "least"},
      {"[params]\nclosed_pose_deg = [-15.0, 25.0]\n", "are the two swapped?"},
      {"[links.tactile]\ntransport = \"can\"\nhost_to_hand_id = 0x02A\nhand_to_host_id = 0x02D\n",
       "bad.toml:3:19: links.tactile.host_to_hand_id: uses CAN ID 0x2A on can0 as the joint link does"},
      {"[links.tactile]\ntransport = \"can\"\nhost_to_hand_id = 0x030\nhand_to_host_id = 0x02B\n",
       "links.tactile.hand_to_host_id: uses CAN ID 0x2B on can0 as the joint link does"},
      {"[links.joints]\ntransport = \"tcp\"\nport = 13000\n[links.tactile]\ntransport = \"tcp\"\n",
       "links.tactile.port: is the joint link's too (192.168.1.42:13000)"},
      {"[links.joints]\ntransport = \"serial\"\ndevice = \"/dev/ttyUSB0\"\n[links.tactile]\ndevice = "
       "\"/dev/ttyUSB0\"\n",
       "bad.toml:5:10: links.tactile.device: is the joint link's too (/dev/ttyUSB0)"},
      {"[links.joints]\ninterface = \"can0/../x\"\n",
       "bad.toml:2:13: links.joints.interface: 'can0/../x' is no network "
       "interface name"},
      {"[links.joints]\ninterface = \"a_very_long_can_name\"\n",
       "links.joints.interface: 'a_very_long_can_name' is no"},
      {"[params]\nmax_input_age_s = 2\n",
       "bad.toml:2:19: params.max_input_age_s: must be at most faults.joint_link_timeout_s (1 s)"},
      {"[socket]\nmax_requests_in_flight = 8\n",
       "bad.toml:1:1: socket.stop_open_reserve: must be below socket.max_requests_in_flight (8): turns, close and "
       "clear would never get through"},
      {"[socket]\nmax_requests_in_flight = 16\nstop_open_reserve = 16\n",
       "bad.toml:3:21: socket.stop_open_reserve: must be below socket.max_requests_in_flight (16)"},
      {"[socket]\nlog_lines_per_window = 101\nlog_window_s = 1\n",
       "bad.toml:2:24: socket.log_lines_per_window: must be at most 100 in 1 s (100 a second): a reconnect loop could "
       "trip journald's rate limit and hide the fault lines"},
      {"[socket]\npath = "
       "\"/run/sdh-teleop/"
       "a-socket-path-far-too-long-for-sun-path-xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx.sock\"\n",
       "bad.toml:2:8: socket.path: is 112 bytes long; a Unix socket path has at most 107"},
      {"[tactile]\ncontroller_threshold = 81\n",
       "bad.toml:2:24: tactile.controller_threshold: must be at most tactile.contact_threshold (80): the controller "
       "would read as 0 texels the daemon counts as contact"},
      {"[tactile]\ncontact_threshold = 40\n",
       "tactile.controller_threshold: must be at most tactile.contact_threshold (40)"},
  };
  for (const auto& c : cases) {
    const ConfigResult r = parse(c.text);
    INFO(c.text << " -> " << r.error);
    CHECK_FALSE(r.config);
    CHECK(r.error.find(c.expected) != std::string::npos);
  }
  // Different interfaces, or one on CAN and one on TCP, share nothing.
  const ConfigResult apart = parse(
      "[links.tactile]\ntransport = \"can\"\ninterface = \"can1\"\nhost_to_hand_id = 0x02A\nhand_to_host_id = 0x02B\n");
  INFO(apart.error);
  CHECK(apart.config);
  // Both thresholds lowered together, or the controller's to 0 (nothing zeroed), are taken.
  const ConfigResult lowered = parse("[tactile]\ncontact_threshold = 40\ncontroller_threshold = 40\n");
  INFO(lowered.error);
  REQUIRE(lowered.config);
  CHECK(lowered.config->controller_threshold == 40);
  CHECK(parse("[tactile]\ncontroller_threshold = 0\n").config);
}

TEST_CASE("every problem of a file is listed at once, each with file:line", "[config]") {
  const ConfigResult r = parse(
      "[params]\nfriction_coefficient = 100\nlost_after_s = 0\nmax_input_age_s = 1000\n"
      "[faults]\njoint_link_timeout_s = 1e9\n[socket]\nidle_timeout_s = 0\ncolour = \"red\"\n");
  REQUIRE_FALSE(r.config);
  INFO(r.error);
  REQUIRE(r.errors.size() == 6);
  CHECK(r.errors[0].rfind("bad.toml:2:24: params.friction_coefficient:", 0) == 0);
  CHECK(r.errors[1].rfind("bad.toml:3:16: params.lost_after_s:", 0) == 0);
  CHECK(r.errors[2].rfind("bad.toml:4:19: params.max_input_age_s:", 0) == 0);
  CHECK(r.errors[3].rfind("bad.toml:6:24: faults.joint_link_timeout_s:", 0) == 0);
  CHECK(r.errors[4].rfind("bad.toml:8:18: socket.idle_timeout_s:", 0) == 0);
  CHECK(r.errors[5] == "bad.toml:9:1: socket.colour: is not a known setting");
  CHECK(std::count(r.error.begin(), r.error.end(), '\n') == 5);
}

TEST_CASE("the configuration must be a regular file: a directory is an error", "[config]") {
  const ConfigResult r = load_config(SDH_CONFIG_DIR);
  CHECK_FALSE(r.config);
  CHECK(r.error == std::string(SDH_CONFIG_DIR) + ": is a directory, not a configuration file");
}

TEST_CASE("the checks made at start: the socket's group and the control group exist, named with their place",
          "[config]") {
  const ConfigResult fine = parse("[socket]\ngroup = \"root\"\n");
  REQUIRE(fine.config);
  CHECK(check_for_start(fine).empty());
  CHECK(fine.config->socket_control_group == "root");  // left out: the socket's group
  const ConfigResult missing = parse("[socket]\ngroup = \"no-such-group-sdh\"\ncontrol_group = \"no-such-either\"\n");
  REQUIRE(missing.config);
  const auto errors = check_for_start(missing);
  REQUIRE(errors.size() == 2);
  CHECK(errors[0].rfind("bad.toml:2:9: socket group 'no-such-group-sdh' does not exist (socket.group", 0) == 0);
  CHECK(errors[1].rfind("bad.toml:3:17: group 'no-such-either' does not exist (socket.control_group", 0) == 0);
  const ConfigResult everyone = parse("[socket]\ngroup = \"\"\n");
  REQUIRE(everyone.config);
  CHECK(everyone.config->socket_control_group.empty());
  CHECK(check_for_start(everyone).empty());
}
