// SPDX-License-Identifier: Apache-2.0
#pragma once
// The sdh-sim command line: which scenario, which transport, where the ground truth goes, how
// long to run and which faults to inject. Parsing only; nothing is opened here.
// Either stream may be moved off the transport onto a pseudo-terminal, as a real hand's
// DSACON32m and SDH2 are reached on RS-232 (the SDH2's binary messages there carry a CRC16).

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sdh::sim {

enum class Transport : std::uint8_t { can, tcp };

/// The bus state a CAN fault window announces with error frames.
enum class BusFault : std::uint8_t { none, warning, passive, bus_off };

struct SimOptions {
  std::string scenario_path;
  Transport transport = Transport::can;
  std::string interface = "vcan0";
  std::uint16_t sdh2_port = 2323;
  std::uint16_t tactile_port = 13000;
  /// Where to make a symbolic link to a pseudo-terminal that carries the tactile stream in place
  /// of the transport; empty: the stream is on the transport.
  std::string tactile_pty_path;
  /// The same for the SDH2 stream: its binary messages then carry the CRC16 of RS-232.
  std::string joints_pty_path;
  std::string truth_path;  ///< empty: no ground truth written
  /// A Unix stream socket to listen on, streaming the truth lines to every reader; empty: none.
  std::string truth_socket_path;
  double seconds = 0.0;  ///< 0: until SIGINT or SIGTERM
  double truth_rate_hz = 50.0;
  /// Per-byte fault rates, applied to both directions of both streams.
  double drop_rate = 0.0;
  double duplicate_rate = 0.0;
  double corrupt_rate = 0.0;
  double delay_rate = 0.0;  ///< a byte that stalls its stream for delay_s
  double delay_s = 0.05;
  std::uint64_t fault_seed = 1;
  /// The rates above start switched off; each SIGRTMIN switches them on or off.
  bool rates_paused = false;
  /// Both links carry nothing from silence_start_s to silence_end_s after the start: the hand
  /// stops answering for a while. Equal values: never.
  double silence_start_s = 0.0;
  double silence_end_s = 0.0;
  /// The DSACON32m ignores commands this long after power-up; a real one takes about 8 s.
  double tactile_boot_s = 8.0;
  /// Tactile dropout: the DSACON32m pushes no frames from start to end (seconds after the
  /// start; equal values: never), and leaves out each pushed frame with tactile_drop_rate.
  double tactile_dropout_start_s = 0.0;
  double tactile_dropout_end_s = 0.0;
  double tactile_drop_rate = 0.0;
  /// CAN only: error frames put the bus into `bus_fault` from bus_fault_start_s to
  /// bus_fault_end_s after the start, and bring it back at the end.
  BusFault bus_fault = BusFault::none;
  double bus_fault_start_s = 0.0;
  double bus_fault_end_s = 0.0;
  /// The hand as a power cycle leaves it, for the daemon's first motion: axes unpowered, and the
  /// base rotation at base_deg (90: the opposed posture, as after a daemon that worked with it).
  bool unpowered = false;
  double base_deg = 90.0;
  /// The fingertip pads the daemon reads, [SDH2 finger 0, finger 2]. pad_scale: each pad's
  /// true sensitivity against the nominal calibration (--pad-scale FINGER=FACTOR): the pad reads
  /// FACTOR times what it carries, as a real pad off its nominal scale, which the pad
  /// calibration is to find. pad_load_n: a known weight's force on the pad, newtons
  /// (--pad-load FINGER=NEWTONS), as a lab lays a mass on a pad facing up to calibrate it.
  std::array<double, 2> pad_scale{1.0, 1.0};
  std::array<double, 2> pad_load_n{};
};

struct ParsedOptions {
  std::optional<SimOptions> options;  ///< absent on an error, --help or --version
  std::string error;                  ///< empty with --help and --version
  bool version = false;               ///< --version: print the version, not the usage
  std::string help;                   ///< with --help: the usage, options and exit statuses
};

/// `args` without the program name. An error names the option and, for a bad value, the value
/// and what it should have been.
ParsedOptions parse_sim_options(const std::vector<std::string>& args);

}  // namespace sdh::sim
