// SPDX-License-Identifier: Apache-2.0
#pragma once
// sdh-teleopd's configuration: the TOML file documented field by field in
// config/sdh-teleopd.toml, read once at start-up into plain structs. Every invalid value is
// refused with the file, line, key and reason; unknown keys are refused too, since a typo in a
// safety limit must not silently fall back to a default.

#include "sdh/link/can_byte_channel.hpp"
#include "sdh/link/serial_channel.hpp"
#include "sdh/params.hpp"
#include "sdh/rt/realtime_setup.hpp"

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace sdh::daemon {

enum class Transport : std::uint8_t { can, tcp, serial };

/// What a joint link on CAN whose interface does not run at the hand's bitrate does at start:
/// stays closed (tried again every 2 s, so that fixing the interface is enough), opens with a
/// warning in the journal, or is not checked.
enum class BitrateCheck : std::uint8_t { refuse, warn, off };

/// How to reach one of the hand's two controllers.
struct LinkConfig {
  Transport transport = Transport::can;
  std::string interface = "can0";
  link::CanStreamIds can_ids{};
  std::string host = "192.168.1.42";
  std::uint16_t port = 0;
  /// With Transport::serial: the port, best a /dev/serial/by-id/... link (it follows the adapter
  /// whichever ttyUSB number it gets). No default: it must be given.
  std::string device;
  std::uint32_t baud = link::SerialByteChannel::kDefaultBaud;
  /// With Transport::can, the joint link only: the bitrate the hand is set to, and what happens
  /// when the interface runs at another (read over rtnetlink at start).
  std::uint32_t bitrate = link::kSdh2CanBitrates[0];
  BitrateCheck bitrate_check = BitrateCheck::refuse;
};

struct DaemonConfig {
  LinkConfig joints{
      Transport::can, "can0", link::kSdh2CanIds, "192.168.1.42", 23, "", link::SerialByteChannel::kDefaultBaud};
  /// A real CAN-attached hand's DSACON32m is on RS-232, so that is the default; its port has
  /// none and must be given. The tactile IDs on CAN are this project's own extension.
  LinkConfig tactile{Transport::serial,
                     "can0",
                     link::kTactileCanIds,
                     "192.168.1.42",
                     13000,
                     "",
                     link::SerialByteChannel::kDefaultBaud};
  /// 100 Hz: the SDH2's ~160 command/reply cycles per second over CAN carry one joint read and,
  /// when a move starts, one target write per tick with room for retries; tactile frames come
  /// at 30 per second, so every frame is seen within a tick of its arrival.
  double loop_rate_hz = 100.0;
  rt::RealtimeSettings realtime{};
  CoreConfig core{};
  /// Each fingertip pad's force scale, [finger 0's, finger 2's]: a pad's force is what its
  /// texels read through core.tactile, times this. 1 is the nominal calibration; `sdh-teleop
  /// calibrate` measures it from a known weight (README "Pad calibration").
  std::array<double, kFingers> pad_scale{1.0, 1.0};
  /// The threshold the daemon sets on the tactile controller for the two fingertip pads: their
  /// texels below it read 0, and RLE frames shrink to fit a 115200-baud line. At most
  /// core.tactile.contact_threshold, so that every texel the core counts as contact still comes;
  /// at that value the core sees exactly what it would from an unthresholded stream. The pads
  /// the daemon does not read get the controller's maximum (README "The tactile stream on its
  /// link").
  std::uint16_t controller_threshold = 80;
  /// No joint reply for this long: fault. Above what one lost reply costs the link (0.1 s for
  /// the reply, then the drain: 50 ms on CAN and TCP, 0.5 s on RS-232; joint_exchange.hpp): a
  /// single lost frame is ridden through, on CAN and TCP up to six in a row; the core acts on no
  /// reading older than max_input_age_s meanwhile.
  double joint_link_timeout_s = 1.0;
  double tactile_stale_s = 0.25;  ///< no tactile frame for this long: fault
  std::string socket_path = "/run/sdh-teleop/command.sock";
  std::string socket_group = "sdh-teleop";
  int max_queued_steps = 50;  ///< turn steps waiting for the core; more are refused
  /// The command socket's limits (README "The command socket"): ordinary client slots, the idle
  /// timeout, connections accepted a second, and the group whose members may send motion
  /// commands ("" every peer; when not given, socket_group).
  int socket_max_clients = 32;
  double socket_idle_timeout_s = 120.0;
  double socket_max_accepts_per_s = 50.0;
  /// Connections beyond max_clients for stop, open, status and help only, and how soon one of
  /// them idle is disconnected.
  int socket_control_slots = 2;
  double socket_control_idle_timeout_s = 10.0;
  /// Replies one client may have waiting before it is not read further (back-pressure).
  int socket_max_pending_replies = 32;
  /// Requests in flight to the control thread, and how many of those only stop and open take.
  int socket_max_requests_in_flight = 64;
  int socket_stop_open_reserve = 8;
  /// Per-connection journal lines logged one by one in a window; the rest summed up in one line.
  int socket_log_lines_per_window = 10;
  double socket_log_window_s = 10.0;
  std::string socket_control_group = "sdh-teleop";
  /// The flight recorder (README "Flight recorder"): the last recorder_seconds of ticks in a ring
  /// of recorder_seconds × loop_rate_hz records (about 0.6 kB each, allocated at start), dumped
  /// into recorder_directory (the unit's StateDirectory) keeping the newest recorder_max_files.
  double recorder_seconds = 10.0;
  std::string recorder_directory = "/var/lib/sdh-teleop/flight";
  int recorder_max_files = 20;
};

struct ConfigResult {
  std::optional<DaemonConfig> config;
  /// When config is empty: every problem found, one a line, each "FILE:LINE:COLUMN: key:
  /// reason" where it has a place in the file ("FILE: reason" otherwise).
  std::string error;
  std::vector<std::string> errors;  ///< the same, one per element
  /// Where each key given was, "FILE:LINE:COLUMN", by its dotted name.
  std::map<std::string, std::string> places;
};

/// Reads and checks a configuration file. Keys left out keep the defaults above.
ConfigResult load_config(const std::string& path);
/// The same, from text; `source_name` stands for the file in messages.
ConfigResult parse_config(std::string_view text, const std::string& source_name);

/// What the daemon checks at start beyond the file itself and `--check-config` checks too: the
/// socket's group and the control group exist. Each problem with the key's place; empty when
/// all is well.
std::vector<std::string> check_for_start(const ConfigResult& loaded);

}  // namespace sdh::daemon
