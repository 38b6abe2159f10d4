// SPDX-License-Identifier: Apache-2.0
#pragma once
// The emulated SDH2 joint controller's firmware: reads the host's requests from a ByteChannel
// (the hand's end), acts on a JointPlant and answers as the firmware does, ASCII and binary on
// the same stream. Replies leave a configurable latency after their request, released by poll()
// without ever blocking. No allocation after construction, no exceptions.
//
// Quirks of the real firmware it keeps, because clients must cope with them:
// - `m` is answered with the move's duration; nothing is sent when the move ends. It enables
//   every axis first, without a word (firmware 0.0.3.1 and later).
// - A blank line (the host's " \r\n" resync) draws no reply.
// - After a reconnect the line still holds what the previous client left: a half-received
//   command and replies not yet sent (keep_stale_bytes_on_reconnect).
// - Optionally the 0.0.2.16 bug: a binary write of fewer than 7 values zeroes the other axes.
// - `selgrip` and `grip` run the firmware's built-in grasps to their end before answering (with
//   the duration) or reading the next request: a grasp cannot be interrupted. They move with
//   the grip currents (`igrip`), enable the axes they move, and leave the hold currents
//   (`ihold`) as the current limits; selgrip then disables the base (axis 0). The targets set
//   with `p` and the velocities of `v` are not changed.
// - `con` selects the pose controller or a velocity controller (1: velocities taken at once,
//   2: reached along acceleration ramps; `v` acts at once, without `m`). A change of controller
//   resets the velocities, accelerations and pose targets to its defaults, as 0.0.2.7 and later do.

#include "sdh/link/byte_channel.hpp"
#include "sdh/link/sdh2_hand_parser.hpp"
#include "sdh/sim/delayed_bytes.hpp"
#include "sdh/sim/joint_plant.hpp"

#include <cstdint>
#include <optional>
#include <string_view>

namespace sdh::sim {

/// What the hand says about itself. The version and the limits are what real SDH2s report
/// (Schunk's library and its release notes): 0.0.3.3, the release SDHLibrary-CPP 0.0.2.10
/// recommends, at least 0.0.3.2 since the emulator serves the tactile controller over TCP
/// (which came with 0.0.3.2). The dates, id and serial number are the emulator's own, since
/// they identify one physical hand. The texts are not copied: what they point to must outlive
/// the server.
struct Sdh2Identity {
  std::string_view version = "0.0.3.3";
  std::string_view version_date = "emulated";
  std::string_view id = "sdh-teleop-emulator";
  std::string_view serial_number = "0";
  std::string_view soc = "emulated";
  std::string_view soc_date = "emulated";
  AxisValues velocity_limits_deg_s{83, 140, 200, 140, 200, 140, 200};
  AxisValues acceleration_limits_deg_s2{5000, 400, 1500, 400, 1500, 400, 1500};
  AxisValues min_angles_deg{0, -90, -90, -90, -90, -90, -90};
  AxisValues max_angles_deg{90, 90, 90, 90, 90, 90, 90};
};

/// The firmware's built-in grasps (`selgrip`, `grip`; SDHLibrary-CPP's eGraspId: 0 centrical,
/// 1 parallel, 2 cylindrical, 3 spherical): the base rotation each takes and its finger pose
/// (axes 1–6) fully open (close ratio 0) and fully closed (1), the pose in between linear in
/// the ratio. The library gives one sample of a real hand, parallel at ratio 0.1: all proximal
/// axes at -66.8°, all distal at 66.8°; the parallel grasp goes through it, the rest are the
/// emulator's own.
struct Sdh2Grasp {
  double base_deg;
  AxisValues open_deg;
  AxisValues closed_deg;
};
constexpr std::size_t kSdh2GraspCount = 4;
using Sdh2Grasps = std::array<Sdh2Grasp, kSdh2GraspCount>;
constexpr Sdh2Grasps kSdh2Grasps{{
    {60.0, {0, -45, 45, -45, 45, -45, 45}, {0, 25, 35, 25, 35, 25, 35}},    // centrical
    {0.0, {0, -76, 76, -76, 76, -76, 76}, {0, 16, -16, 16, -16, 16, -16}},  // parallel
    {0.0, {0, -40, 40, -40, 40, -40, 40}, {0, 45, 45, 45, 45, 45, 45}},     // cylindrical
    {60.0, {0, -40, 40, -40, 40, -40, 40}, {0, 40, 40, 40, 40, 40, 40}},    // spherical
}};

struct Sdh2ServerConfig {
  Sdh2Identity identity{};
  /// From a request's arrival to its reply. About 3–6 ms gives the ~160 cycles per second
  /// Schunk measured over CAN.
  double reply_latency_s = 0.004;
  /// Firmware 0.0.2.16: a binary write with nb_valid < 7 sets the other axes to 0.
  bool partial_binary_write_zeroes_others = false;
  Sdh2Grasps grasps = kSdh2Grasps;
  /// A confused firmware: `m` answers this duration instead of the move's own (which still runs).
  std::optional<double> reported_move_duration_s;
  /// A real hand's line keeps a crashed client's half command and unsent replies across a
  /// reconnect; false clears both when the channel comes back.
  bool keep_stale_bytes_on_reconnect = true;
  /// The link's framing: on RS-232 binary requests and replies carry a CRC16, and a request whose
  /// CRC does not match is answered with crc_error (binary, with a good CRC) and not acted on.
  sdh2::BinaryCrc binary_crc = sdh2::BinaryCrc::none;
  // Power-on state of the settings (the firmware's defaults: 40 °/s and 100 °/s²).
  AxisValues initial_velocities_deg_s{40, 40, 40, 40, 40, 40, 40};
  AxisValues initial_accelerations_deg_s2{100, 100, 100, 100, 100, 100, 100};
  AxisValues initial_current_limits_a{0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5};
  AxisValues initial_grip_currents_a{0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5};
  AxisValues initial_hold_currents_a{0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1};
  // The emulator's choice: the references do not say what the firmware powers up with.
  sdh2::Controller initial_controller = sdh2::Controller::pose;
  sdh2::VelocityProfile initial_profile = sdh2::VelocityProfile::ramp;
  bool initially_powered = true;
};

struct Sdh2ServerCounters {
  std::uint64_t requests = 0;       ///< parsed requests, refused ones included
  std::uint64_t replies = 0;        ///< replies queued (errors included)
  std::uint64_t error_replies = 0;  ///< E<n> lines and binary replies with a status other than ok
  std::uint64_t moves = 0;          ///< `m` requests that started a move
  // The record of what was asked that moves the hand or could, refused requests included, so a
  // test can tell that nobody moved it unasked: `m`, writes of targets (`p`, `tpap`), of
  // velocities (`tvav`) and of axis power.
  std::uint64_t move_requests = 0;
  std::uint64_t target_writes = 0;
  std::uint64_t velocity_writes = 0;
  std::uint64_t power_writes = 0;
  std::uint64_t motion_requests() const { return move_requests + target_writes + velocity_writes + power_writes; }
  std::uint64_t dropped_replies = 0;  ///< no room in the reply queue: the host sees a timeout
  std::uint64_t reconnects = 0;
};

class Sdh2Server {
 public:
  /// `plant` must outlive the server. The plant receives the initial settings at once.
  Sdh2Server(JointPlant& plant, const Sdh2ServerConfig& config = {});

  /// One tick: reads what `channel` received, answers it, and sends the replies due by `now_s`
  /// (a monotonic clock). The caller services the channel.
  void poll(double now_s, link::ByteChannel& channel);

  const Sdh2ServerCounters& counters() const { return counters_; }
  sdh2::RequestCounters parser_counters() const { return parser_.counters(); }

 private:
  /// The writable per-axis settings, as the firmware keeps them.
  struct Targets {
    AxisValues angles_deg{};
    AxisValues velocities_deg_s{};
    AxisValues accelerations_deg_s2{};
    AxisValues power{};
    AxisValues current_limits_a{};
    AxisValues grip_currents_a{};
    AxisValues hold_currents_a{};
  };
  /// The answer to one request, before encoding.
  struct Answer {
    sdh2::ReturnCode status = sdh2::ReturnCode::ok;
    std::array<double, sdh2::kMaxValues> values{};
    std::size_t value_count = 0;
    std::string_view text{};  ///< a text reply (`ver`)
    double delay_s = 0.0;     ///< answered this much later than usual (a grasp's duration)
  };
  /// What the end of a grasp's move leaves behind.
  struct GraspEnd {
    bool pending = false;
    double at_s = 0.0;
    bool disable_base = false;  ///< selgrip's "@Disabling axis 0"
  };

  void handle(const sdh2::ReceivedRequest& request, double now_s);
  void count_motion_request(const sdh2::ReceivedRequest& request);
  Answer answer(const sdh2::ReceivedRequest& request);
  /// A read or write of a per-axis setting, checked against [min, max] per axis.
  Answer setting(const sdh2::ReceivedRequest& request, AxisValues& setting, const AxisValues& min,
                 const AxisValues& max);
  /// Hands a changed setting to the plant.
  void apply(sdh2::Command command);
  /// The settings a newly selected controller starts with.
  void take_controller_defaults();
  /// `selgrip=N` and `grip=close,velocity`.
  Answer select_grasp(const sdh2::ReceivedRequest& request, double now_s);
  Answer grip(const sdh2::ReceivedRequest& request, double now_s);
  /// Moves to `angles_deg` at most at `velocities_deg_s` with the grip currents on the axes of
  /// `moving`, powering them; returns the duration, after which finish_grasp() runs.
  double start_grasp_move(const AxisValues& angles_deg, const AxisValues& velocities_deg_s, const AxisFlags& moving,
                          bool disable_base, double now_s);
  /// The hold currents, the base disabled after selgrip, and the host's targets and velocities
  /// back in the plant.
  void finish_grasp();
  /// Hands the host's controller, targets, velocities and accelerations back to the plant after
  /// a grasp, once something is to move the hand again.
  void restore_after_grasp();
  void queue_reply(const sdh2::ReceivedRequest& request, const Answer& answer, double now_s);

  JointPlant& plant_;
  Sdh2ServerConfig config_;
  sdh2::RequestParser parser_;
  DelayedBytes replies_;
  Targets targets_{};
  sdh2::Controller controller_;
  sdh2::VelocityProfile profile_;
  std::size_t grasp_ = 0;     ///< the grasp selgrip selected last
  double close_ratio_ = 0.0;  ///< the close ratio grip reached last
  GraspEnd grasp_end_{};
  bool grasp_in_plant_ = false;  ///< the plant still has the last grasp's settings
  /// When the last queued reply is due: the firmware answers one request after the other.
  double last_due_s_ = 0.0;
  bool was_connected_ = true;
  Sdh2ServerCounters counters_{};
};

}  // namespace sdh::sim
