// SPDX-License-Identifier: Apache-2.0
#include "config.hpp"

#include "sdh/link/dsacon_commands.hpp"

#include "control_messages.hpp"
#include "joint_exchange.hpp"
#include "listen_socket.hpp"
#include "sdh/kinematics.hpp"

#include <sys/stat.h>
#include <sys/un.h>

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <vector>

namespace sdh::daemon {

namespace {

std::string format(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// What reading the file found: every problem, the keys refused, and where each key was given.
struct Problems {
  std::vector<std::string> errors;
  std::set<std::string> refused;
  std::map<std::string, std::string> places;
};

/// Walks one table of the file: reads the keys it knows, remembers them, and names the first
/// problem with its place in the file.
class Section {
 public:
  Section(const toml::table* table, std::string path, const std::string& source, Problems& problems)
      : table_(table), path_(std::move(path)), source_(source), problems_(problems) {}

  /// A sub-table; a missing one reads as empty (all defaults).
  Section section(std::string_view key) {
    known_.insert(std::string(key));
    const toml::node* node = table_ ? table_->get(key) : nullptr;
    if (node && !node->is_table()) fail(node, key, "must be a table");
    return Section(node ? node->as_table() : nullptr, qualified(key), source_, problems_);
  }

  void number(std::string_view key, double& out, const std::function<bool(double)>& valid, const char* requirement) {
    const toml::node* node = get(key);
    if (!node) return;
    const std::optional<double> v = node->value<double>();  // integers are accepted as numbers
    if (!v || !std::isfinite(*v)) return fail(node, key, "must be a number");
    if (!valid(*v)) return fail(node, key, std::string("must be ") + requirement + " (got " + format(*v) + ")");
    out = *v;
  }

  /// A number in the file that the program keeps in other units (degrees in the file, radians
  /// inside): `scale` converts.
  void scaled(std::string_view key, double& out, double scale, const std::function<bool(double)>& valid,
              const char* requirement) {
    double file_value = out / scale;
    number(key, file_value, valid, requirement);
    out = file_value * scale;
  }

  template <class Int>
  void integer(std::string_view key, Int& out, std::int64_t lo, std::int64_t hi) {
    const toml::node* node = get(key);
    if (!node) return;
    const std::optional<std::int64_t> v = node->is_integer() ? node->value<std::int64_t>() : std::nullopt;
    if (!v) return fail(node, key, "must be an integer");
    if (*v < lo || *v > hi) {
      return fail(
          node, key,
          "must be from " + std::to_string(lo) + " to " + std::to_string(hi) + " (got " + std::to_string(*v) + ")");
    }
    out = static_cast<Int>(*v);
  }

  void text(std::string_view key, std::string& out, bool allow_empty = false) {
    const toml::node* node = get(key);
    if (!node) return;
    const std::optional<std::string> v = node->value<std::string>();
    if (!v) return fail(node, key, "must be a string");
    if (!allow_empty && v->empty()) return fail(node, key, "must not be empty");
    out = *v;
  }

  /// One of `choices`, given as (name, value) pairs.
  template <class E>
  void choice(std::string_view key, E& out, std::initializer_list<std::pair<const char*, E>> choices) {
    const toml::node* node = get(key);
    if (!node) return;
    const std::optional<std::string> v = node->value<std::string>();
    std::string names;
    for (const auto& [name, value] : choices) {
      if (v && *v == name) {
        out = value;
        return;
      }
      names += names.empty() ? "" : ", ";
      names += std::string("\"") + name + "\"";
    }
    fail(node, key, "must be one of " + names);
  }

  /// A pose: [proximal, distal] in degrees.
  void pose(std::string_view key, FingerJoints& out, double limit_deg) {
    const toml::node* node = get(key);
    if (!node) return;
    const toml::array* a = node->as_array();
    if (!a || a->size() != 2 || !(*a)[0].value<double>() || !(*a)[1].value<double>()) {
      return fail(node, key, "must be [proximal_deg, distal_deg]");
    }
    const double p = *(*a)[0].value<double>(), d = *(*a)[1].value<double>();
    if (!(std::abs(p) <= limit_deg && std::abs(d) <= limit_deg)) {
      return fail(node, key, "angles must be within ±" + format(limit_deg) + " degrees");
    }
    out = {deg_to_rad(p), deg_to_rad(d)};
  }

  /// N numbers in an array, each `valid`; `shape` says what the array holds.
  template <std::size_t N>
  void numbers(std::string_view key, std::array<double, N>& out, const std::function<bool(double)>& valid,
               const char* requirement, const char* shape) {
    const toml::node* node = get(key);
    if (!node) return;
    const toml::array* a = node->as_array();
    if (!a || a->size() != N) return fail(node, key, std::string("must be ") + shape);
    std::array<double, N> values{};
    for (std::size_t i = 0; i < N; ++i) {
      const std::optional<double> v = (*a)[i].value<double>();
      if (!v || !std::isfinite(*v)) return fail(node, key, std::string("must be ") + shape);
      if (!valid(*v)) {
        return fail(&(*a)[i], key, std::string("each must be ") + requirement + " (got " + format(*v) + ")");
      }
      values[i] = *v;
    }
    out = values;
  }

  /// Refuses every key of this table that was not read: a misspelt key must not be ignored.
  void refuse_unknown() {
    if (!table_) return;
    for (const auto& [key, node] : *table_) {
      // Named where the key is written, not where its value is.
      if (!known_.count(std::string(key.str()))) fail_at(key.source(), key.str(), "is not a known setting");
    }
  }

  /// Whether the file gives `key` in this table.
  bool given(std::string_view key) const { return table_ && table_->get(key); }

  /// Whether `key` of this table was refused already (a cross-check on it would judge a default).
  bool refused(std::string_view key) const { return problems_.refused.count(qualified(key)) > 0; }

  /// Reports a problem found after reading, at this table's place in the file.
  void fail_here(std::string_view key, const std::string& reason) {
    const toml::node* node = table_ ? table_->get(key) : nullptr;
    fail(node ? node : table_, key, reason);
  }

 private:
  const toml::node* get(std::string_view key) {
    known_.insert(std::string(key));
    const toml::node* node = table_ ? table_->get(key) : nullptr;
    if (node) problems_.places[qualified(key)] = place(node->source());
    return node;
  }
  std::string qualified(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }
  std::string place(const toml::source_region& where) const {
    std::ostringstream s;
    s << source_;
    if (where.begin) s << ":" << where.begin.line << ":" << where.begin.column;
    return s.str();
  }
  void fail(const toml::node* node, std::string_view key, const std::string& reason) {
    fail_at(node ? node->source() : toml::source_region{}, key, reason);
  }
  void fail_at(const toml::source_region& where, std::string_view key, const std::string& reason) {
    // Every problem is reported, in the file's order of reading, so that one run names them all.
    problems_.refused.insert(qualified(key));
    problems_.errors.push_back(place(where) + ": " + qualified(key) + ": " + reason);
  }

  const toml::table* table_;
  std::string path_;
  const std::string& source_;
  Problems& problems_;
  std::set<std::string> known_;
};

/// IFNAMSIZ: an interface name and its NUL.
constexpr std::size_t kInterfaceNameBytes = 16;
/// How much closer the closed pose's fingertips must be than the open pose's.
constexpr double kMinPoseGapDifference_mm = 5.0;

bool positive(double v) { return v > 0.0; }
bool non_negative(double v) { return v >= 0.0; }
/// [lo, hi] and (lo, hi].
std::function<bool(double)> within(double lo, double hi) {
  return [lo, hi](double v) { return v >= lo && v <= hi; };
}
std::function<bool(double)> above(double lo, double hi) {
  return [lo, hi](double v) { return v > lo && v <= hi; };
}

/// Which of the hand's links a section describes: the joint link has a CAN bitrate to check, and
/// the tactile link's default transport is the serial port.
enum class LinkRole : bool { joints, tactile };

/// The joint link's CAN bitrate, one the SDH2 can be set to, and what a mismatch does.
void read_bitrate(Section& s, LinkConfig& link) {
  s.integer("bitrate", link.bitrate, 1, 1'000'000);
  const auto& allowed = link::kSdh2CanBitrates;
  if (std::find(allowed.begin(), allowed.end(), link.bitrate) == allowed.end()) {
    std::string names;
    for (const std::uint32_t b : allowed) names += (names.empty() ? "" : ", ") + std::to_string(b);
    s.fail_here("bitrate",
                "must be one the SDH2 can be set to: " + names + " (got " + std::to_string(link.bitrate) + ")");
  }
  s.choice("bitrate_check", link.bitrate_check,
           {{"refuse", BitrateCheck::refuse}, {"warn", BitrateCheck::warn}, {"off", BitrateCheck::off}});
}

void read_link(Section s, LinkConfig& link, LinkRole role) {
  s.choice("transport", link.transport,
           {{"can", Transport::can}, {"tcp", Transport::tcp}, {"serial", Transport::serial}});
  s.text("interface", link.interface);
  s.integer("host_to_hand_id", link.can_ids.host_to_hand, 0, 0x7FF);
  s.integer("hand_to_host_id", link.can_ids.hand_to_host, 0, 0x7FF);
  s.text("host", link.host);
  s.integer("port", link.port, 1, 65535);
  if (link.can_ids.host_to_hand == link.can_ids.hand_to_host) {
    s.fail_here("hand_to_host_id", "must differ from host_to_hand_id");
  }
  if (role == LinkRole::joints) read_bitrate(s, link);
  // On RS-232 both controllers run at 115200 8N1; the SDH2's binary messages then carry a CRC16,
  // which the joint link writes and checks (the transport says so, there is nothing to set).
  s.text("device", link.device);
  s.integer("baud", link.baud, 1, 4'000'000);
  if (!link::SerialByteChannel::supports_baud(link.baud)) {
    s.fail_here("baud", "must be one of " + link::SerialByteChannel::supported_bauds() + " (got " +
                            std::to_string(link.baud) + ")");
  }
  // Unknown keys first: a misspelt `device` is named as such, not as a missing one.
  s.refuse_unknown();
  if (link.transport == Transport::serial && link.device.empty()) {
    if (role == LinkRole::tactile) {
      // Serial is the tactile link's default, so a file that names no link lands here too.
      s.fail_here("device",
                  "must be given with transport = \"serial\" (the tactile link's default): the port, "
                  "e.g. /dev/serial/by-id/...; or set transport = \"can\" or \"tcp\"");
    } else {
      s.fail_here("device",
                  "must be given with transport = \"serial\": the SDH2's RS-232 port, e.g. "
                  "/dev/serial/by-id/...");
    }
  }
}

void read_params(Section s, CoreConfig& core) {
  ManipulationParams& p = core.params;
  // Forces: the fingertip pads read up to about 20 N before whole regions saturate, and the
  // objects this method is for (cups, wooden and plastic parts) are handled at a few newtons.
  s.number("desired_force_n", p.desired_force_n, within(0.2, 10), "from 0.2 to 10");
  s.number("min_force_n", p.force_band.min_n, within(0.1, 10), "from 0.1 to 10");
  s.number("max_force_n", p.force_band.max_n, within(0.3, 15), "from 0.3 to 15");
  s.number("distance_step_mm", p.force_band.step_mm, above(0, 5), "in (0, 5]");
  s.number("release_step_mm", p.force_band.release_step_mm, above(0, 5), "in (0, 5]");
  s.scaled(
      "turn_step_deg", p.turn_step_rad, deg_to_rad(1.0), [](double v) { return v > 0 && v <= 5; }, "in (0, 5]");
  // μ above 1 would let turns run up to 45° off the contact normal and beyond, which no pad on
  // wood, cardboard or plastic holds; below 0.05 nothing could turn.
  s.number("friction_coefficient", p.friction_coefficient, within(0.05, 1), "from 0.05 to 1");
  s.number("max_squeeze_mm", p.max_squeeze_mm, above(0, 15), "in (0, 15]");
  // Below the pads' noise a lost object would not be seen as lost; 0 never is by force.
  s.number("lost_force_n", p.lost_force_n, within(0.05, 10), "from 0.05 to 10");
  // Three tactile frames at least, so that one noisy frame does not drop a grasp; at most 2 s of
  // turning an object that has gone.
  s.number("lost_after_s", p.lost_after_s, within(0.1, 2), "from 0.1 to 2");
  // Two tactile frames at least (30 a second), or readings would be too old half the time; at
  // most 5 s, what a loaded test machine needs (0.25 s on a hand).
  s.number("max_input_age_s", p.max_input_age_s, within(0.05, 5), "from 0.05 to 5");
  s.pose("open_pose_deg", p.open_pose, 90.0);
  s.pose("closed_pose_deg", p.closed_pose, 90.0);
  s.scaled(
      "close_speed_deg_s", p.close_speed_rad_s, deg_to_rad(1.0), [](double v) { return v > 0 && v <= 100; },
      "in (0, 100]");
  s.number(
      "close_lead_mm", p.close_lead_mm, [](double v) { return v > 0 && v <= 10; }, "in (0, 10]");
  s.number("close_timeout_s", p.close_timeout_s, above(0, 60), "in (0, 60]");
  s.scaled("pose_tolerance_deg", p.pose_tolerance_rad, deg_to_rad(1.0), positive, "> 0");
  s.scaled("settle_tolerance_deg", p.settle_tolerance_rad, deg_to_rad(1.0), positive, "> 0");
  s.number("settle_time_s", p.settle_time_s, above(0, 2), "in (0, 2]");
  s.number("move_timeout_s", p.move_timeout_s, above(0, 10), "in (0, 10]");
  s.number("regulation_interval_s", p.regulation_interval_s, within(0, 5), "from 0 to 5");
  s.number("pad_tip_margin_mm", p.pad_tip_margin_mm, non_negative, ">= 0");
  s.number("pad_joint_margin_mm", p.pad_joint_margin_mm, non_negative, ">= 0");
  s.number("slip_creep_mm", p.slip.creep_mm, positive, "> 0");
  s.number(
      "slip_force_drop_fraction", p.slip.force_drop_fraction, [](double v) { return v > 0 && v < 1; }, "in (0, 1)");
  s.number("slip_rolling_mm", p.slip.rolling_mm, positive, "> 0");
  s.number("slip_quiet_s", p.slip_quiet_s, within(0, 10), "from 0 to 10");
  s.number("grip_step_n", p.grip_step_n, within(0, 5), "from 0 to 5");
  s.number("max_grip_force_n", p.max_grip_force_n, within(0.3, 20), "from 0.3 to 20");
  s.number("carry_force_n", p.carry_force_n, within(0, 20), "from 0 to 20");
  s.number("uncertainty_per_turn", p.uncertainty_per_turn, non_negative, ">= 0");
  s.number("uncertainty_per_turn_at_cone_edge", p.uncertainty_per_turn_at_cone_edge, non_negative, ">= 0");
  s.number("uncertainty_per_friction_refusal", p.uncertainty_per_friction_refusal, non_negative, ">= 0");
  s.scaled("uncertainty_per_slip_mm_deg", p.uncertainty_per_slip_mm_rad, deg_to_rad(1.0), non_negative, ">= 0");
  s.scaled("trusted_uncertainty_deg", p.trusted_uncertainty_rad, deg_to_rad(1.0), positive, "> 0");
  s.refuse_unknown();
}

/// A pad scale beyond these is no calibration but a fault: a pad reading a quarter or four times
/// what it carries is damaged, loose, or set to another sensitivity than the others.
constexpr double kMinPadScale = 0.25;
constexpr double kMaxPadScale = 4.0;

void read_tactile(Section s, TactileCalibration& t, std::array<double, kFingers>& pad_scale,
                  std::uint16_t& controller_threshold) {
  s.number("pressure_n_per_mm2_per_count", t.pressure_n_per_mm2_per_count, positive, "> 0");
  s.numbers(
      "pad_scale", pad_scale, [](double v) { return v >= kMinPadScale && v <= kMaxPadScale; }, "from 0.25 to 4",
      "[finger_0, finger_2], two numbers");
  s.integer("contact_threshold", t.contact_threshold, 0, 4095);
  s.integer("saturation_value", t.saturation_value, 1, 4095);
  s.number("min_contact_force_n", t.min_contact_force_n, non_negative, ">= 0");
  s.integer("controller_threshold", controller_threshold, 0, 4095);
  if (!s.refused("controller_threshold") && !s.refused("contact_threshold") &&
      controller_threshold > t.contact_threshold) {
    s.fail_here("controller_threshold", "must be at most tactile.contact_threshold (" +
                                            std::to_string(t.contact_threshold) +
                                            "): the controller would read as 0 texels the daemon counts as contact");
  }
  s.refuse_unknown();
}

/// A result with every problem found, the first line first.
ConfigResult failed(std::vector<std::string> errors) {
  ConfigResult r;
  for (const std::string& e : errors) r.error += (r.error.empty() ? "" : "\n") + e;
  r.errors = std::move(errors);
  return r;
}

/// A SocketCAN interface name as the kernel takes it (dev_valid_name): 1 to 15 bytes, not "." or
/// "..", no '/', ':' or blank.
void check_interface_name(Section& s, const LinkConfig& link) {
  if (link.transport != Transport::can || s.refused("interface")) return;
  const std::string& name = link.interface;
  const bool bad_char = std::any_of(name.begin(), name.end(), [](char ch) {
    return ch == '/' || ch == ':' || std::isspace(static_cast<unsigned char>(ch)) || ch == '\0';
  });
  if (name.size() >= kInterfaceNameBytes || name == "." || name == ".." || bad_char) {
    s.fail_here("interface", "'" + name + "' is no network interface name (1 to " +
                                 std::to_string(kInterfaceNameBytes - 1) + " bytes, no '/', ':' or blank)");
  }
}

/// The two links must not share a channel: the same CAN IDs on one interface would feed each
/// link the other's bytes, and one TCP server or serial port cannot be both controllers.
void check_links_apart(Section& tactile_section, const LinkConfig& joints, const LinkConfig& tactile) {
  if (joints.transport != tactile.transport) return;
  switch (joints.transport) {
    case Transport::can: {
      if (joints.interface != tactile.interface) return;
      const std::array<std::uint32_t, 2> a{joints.can_ids.host_to_hand, joints.can_ids.hand_to_host};
      const std::array<std::uint32_t, 2> b{tactile.can_ids.host_to_hand, tactile.can_ids.hand_to_host};
      for (const std::uint32_t id : a) {
        if (std::find(b.begin(), b.end(), id) != b.end()) {
          std::ostringstream m;
          m << "uses CAN ID 0x" << std::hex << std::uppercase << id << " on "
            << tactile.interface << " as the joint link does: each link needs its own two IDs";
          return tactile_section.fail_here(id == b[0] ? "host_to_hand_id" : "hand_to_host_id", m.str());
        }
      }
      return;
    }
    case Transport::tcp:
      if (joints.host == tactile.host && joints.port == tactile.port) {
        tactile_section.fail_here("port", "is the joint link's too (" + joints.host + ":" +
                                              std::to_string(joints.port) + "): each controller has its own server");
      }
      return;
    case Transport::serial:
      if (!joints.device.empty() && joints.device == tactile.device) {
        tactile_section.fail_here(
            "device", "is the joint link's too (" + joints.device + "): each controller has its own serial port");
      }
      return;
  }
}

/// The closed pose must bring the fingertips closer together than the open one: swapped, "open"
/// would close on the object and "close" would open.
void check_poses(Section& s, const CoreConfig& core) {
  if (s.refused("open_pose_deg") || s.refused("closed_pose_deg")) return;
  const HandGeometry& hand = core.hand;
  const auto gap_mm = [&](const FingerJoints& q) {
    const Vec2 tip{hand.distal_link_mm, 0.0};
    return (tip_point_to_world(forward_pose(hand, 0, q), tip) - tip_point_to_world(forward_pose(hand, 1, q), tip))
        .norm();
  };
  const double open_mm = gap_mm(core.params.open_pose), closed_mm = gap_mm(core.params.closed_pose);
  if (!(closed_mm + kMinPoseGapDifference_mm <= open_mm)) {
    s.fail_here("closed_pose_deg", "must put the fingertips closer together than open_pose_deg, by " +
                                       format(kMinPoseGapDifference_mm) + " mm at least (closed " +
                                       format(std::round(closed_mm)) + " mm apart, open " +
                                       format(std::round(open_mm)) + " mm): are the two swapped?");
  }
}

/// The command socket's room for stop: its control slots and the requests in flight kept for stop
/// and open (README "The command socket").
void read_socket_reserves(Section& s, DaemonConfig& c) {
  // At least one control slot, or stop cannot get through with every ordinary slot taken.
  s.integer("control_slots", c.socket_control_slots, 1, 64);
  // A control slot is the next operator's last resort: held idle for long it locks them out.
  s.number(
      "control_idle_timeout_s", c.socket_control_idle_timeout_s, [](double v) { return v >= 1 && v <= 600; },
      "from 1 to 600");
  s.integer("max_pending_replies", c.socket_max_pending_replies, 1, 1000);
  // The reply queue to the socket thread holds 64: more in flight could make the control thread
  // drop a reply, and leave its client waiting for ever.
  s.integer("max_requests_in_flight", c.socket_max_requests_in_flight, 2,
            static_cast<std::int64_t>(ReplyQueue::capacity()));
  s.integer("stop_open_reserve", c.socket_stop_open_reserve, 1, static_cast<std::int64_t>(ReplyQueue::capacity()) - 1);
  if (!s.refused("stop_open_reserve") && !s.refused("max_requests_in_flight") &&
      c.socket_stop_open_reserve >= c.socket_max_requests_in_flight) {
    s.fail_here("stop_open_reserve", "must be below socket.max_requests_in_flight (" +
                                         std::to_string(c.socket_max_requests_in_flight) +
                                         "): turns, close and clear would never get through");
  }
}

/// journald drops a service's lines beyond its rate limit (by default 10000 in 30 s), the fault
/// lines among them: the per-connection lines stay far below it.
constexpr double kMaxConnectionLinesPerSecond = 100.0;

/// How many per-connection journal lines the socket logs one by one, and in what window.
void read_socket_journal(Section& s, DaemonConfig& c) {
  s.integer("log_lines_per_window", c.socket_log_lines_per_window, 1, 10000);
  s.number(
      "log_window_s", c.socket_log_window_s, [](double v) { return v >= 1 && v <= 3600; }, "from 1 to 3600");
  if (!s.refused("log_lines_per_window") && !s.refused("log_window_s") &&
      c.socket_log_lines_per_window > kMaxConnectionLinesPerSecond * c.socket_log_window_s) {
    s.fail_here("log_lines_per_window",
                "must be at most " + format(kMaxConnectionLinesPerSecond * c.socket_log_window_s) + " in " +
                    format(c.socket_log_window_s) + " s (" + format(kMaxConnectionLinesPerSecond) +
                    " a second): a reconnect loop could trip journald's rate limit and hide the fault lines");
  }
}

/// What the fault limits must leave the links they watch. The joint link's exchange is built in
/// for each transport (joint_exchange.hpp), as is the tactile controller's push rate.
void check_faults(Section& s, const DaemonConfig& c) {
  const double recovery_s = joint_recovery_s(c.joints.transport);
  if (!s.refused("joint_link_timeout_s") && c.joint_link_timeout_s <= recovery_s) {
    s.fail_here("joint_link_timeout_s",
                "must be above " + format(recovery_s) + " s, what the joint link takes on " +
                    (c.joints.transport == Transport::serial ? "RS-232" : "CAN and TCP") +
                    " to recover from one lost reply (its timeout and the drain after it): one lost reply would "
                    "latch hand_link_timeout");
  }
  const double two_frames_s = 2.0 / dsacon::kPushFramesPerSecond;
  if (!s.refused("tactile_stale_s") && c.tactile_stale_s <= two_frames_s) {
    s.fail_here("tactile_stale_s", "must be above " + format(two_frames_s) +
                                       " s, two of the tactile controller's frame intervals: one late frame would "
                                       "latch tactile_stale");
  }
}

}  // namespace

ConfigResult parse_config(std::string_view text, const std::string& source_name) {
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << source_name << ":" << e.source().begin.line << ":" << e.source().begin.column << ": " << e.description();
    return failed({s.str()});
  }

  DaemonConfig c;
  Problems problems;
  Section top(&root, "", source_name, problems);
  {
    Section links = top.section("links");
    Section joints = links.section("joints");
    Section tactile = links.section("tactile");
    read_link(joints, c.joints, LinkRole::joints);
    read_link(tactile, c.tactile, LinkRole::tactile);
    check_interface_name(joints, c.joints);
    check_interface_name(tactile, c.tactile);
    check_links_apart(tactile, c.joints, c.tactile);
    links.refuse_unknown();
  }
  {
    Section loop = top.section("loop");
    loop.number(
        "rate_hz", c.loop_rate_hz, [](double v) { return v >= 10 && v <= 1000; }, "from 10 to 1000");
    loop.refuse_unknown();
  }
  {
    Section realtime = top.section("realtime");
    realtime.choice("mode", c.realtime.mode,
                    {{"enforce", rt::RealtimeMode::enforce},
                     {"warn", rt::RealtimeMode::warn},
                     {"ignore", rt::RealtimeMode::ignore}});
    realtime.integer("priority", c.realtime.priority, 1, 99);
    realtime.integer("cpu", c.realtime.cpu, -1, 1023);
    std::size_t heap_mb = c.realtime.heap_reserve_bytes >> 20;
    realtime.integer("heap_reserve_mb", heap_mb, 0, 1024);
    c.realtime.heap_reserve_bytes = heap_mb << 20;
    realtime.refuse_unknown();
  }
  Section params = top.section("params");
  read_params(params, c.core);
  check_poses(params, c.core);
  read_tactile(top.section("tactile"), c.core.tactile, c.pad_scale, c.controller_threshold);
  {
    Section faults = top.section("faults");
    // At most 5 s: a dead link is noticed only after the hand has held still unwatched that long
    // (a loaded test machine needs a few seconds; a hand 1 s and 0.25 s).
    faults.number("joint_link_timeout_s", c.joint_link_timeout_s, above(0, 5), "in (0, 5]");
    faults.number("tactile_stale_s", c.tactile_stale_s, above(0, 5), "in (0, 5]");
    check_faults(faults, c);
    if (!faults.refused("joint_link_timeout_s") && !params.refused("max_input_age_s") &&
        c.core.params.max_input_age_s > c.joint_link_timeout_s) {
      params.fail_here("max_input_age_s", "must be at most faults.joint_link_timeout_s (" +
                                              format(c.joint_link_timeout_s) +
                                              " s): a reading older than a link taken for dead is never acted on");
    }
    faults.refuse_unknown();
  }
  {
    Section socket = top.section("socket");
    socket.text("path", c.socket_path);
    socket.text("group", c.socket_group, true);
    socket.integer("max_queued_steps", c.max_queued_steps, 1, 1000);
    socket.integer("max_clients", c.socket_max_clients, 1, 1024);
    socket.number(
        "idle_timeout_s", c.socket_idle_timeout_s, [](double v) { return v >= 5 && v <= 3600; }, "from 5 to 3600");
    socket.number(
        "max_accepts_per_s", c.socket_max_accepts_per_s, [](double v) { return v >= 1 && v <= 1000; },
        "from 1 to 1000");
    read_socket_reserves(socket, c);
    read_socket_journal(socket, c);
    c.socket_control_group = c.socket_group;
    if (socket.given("control_group")) socket.text("control_group", c.socket_control_group, true);
    // The daemon binds it unless systemd passes the socket: sun_path holds 107 bytes and a NUL.
    if (!socket.refused("path") && c.socket_path.size() >= sizeof(sockaddr_un::sun_path)) {
      socket.fail_here("path", "is " + std::to_string(c.socket_path.size()) +
                                   " bytes long; a Unix socket path has at most " +
                                   std::to_string(sizeof(sockaddr_un::sun_path) - 1));
    }
    socket.refuse_unknown();
  }
  {
    Section recorder = top.section("recorder");
    // At least a second, to hold a turn step and what led to it; at most a minute, some 3.5 MB at
    // 100 Hz (35 MB at 1000 Hz), allocated and locked at start.
    recorder.number(
        "seconds", c.recorder_seconds, [](double v) { return v >= 1 && v <= 60; }, "from 1 to 60");
    recorder.text("directory", c.recorder_directory);
    recorder.integer("max_files", c.recorder_max_files, 1, 1000);
    if (!recorder.refused("directory") && c.recorder_directory.front() != '/') {
      recorder.fail_here("directory", "must be an absolute path (got \"" + c.recorder_directory + "\")");
    }
    recorder.refuse_unknown();
  }
  top.refuse_unknown();

  // What no single key can say, as the core defines it: the last guard, once every key is right
  // (it names only its first problem, and without a line).
  if (problems.errors.empty()) {
    if (const char* problem = first_config_error(c.core)) problems.errors.push_back(source_name + ": " + problem);
  }
  if (!problems.errors.empty()) return failed(std::move(problems.errors));
  ConfigResult result{c, {}, {}, std::move(problems.places)};
  return result;
}

ConfigResult load_config(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    return failed({path + ": cannot read the configuration file (" + std::strerror(errno) + ")"});
  }
  // A directory opens and reads as empty, which would be every default: refused by name.
  if (!S_ISREG(st.st_mode)) {
    return failed(
        {path + ": is " + (S_ISDIR(st.st_mode) ? "a directory" : "not a regular file") + ", not a configuration file"});
  }
  std::ifstream in(path);
  if (!in) return failed({path + ": cannot read the configuration file"});
  std::ostringstream text;
  text << in.rdbuf();
  return parse_config(text.str(), path);
}

std::vector<std::string> check_for_start(const ConfigResult& loaded) {
  std::vector<std::string> errors;
  if (!loaded.config) return errors;
  const DaemonConfig& c = *loaded.config;
  const auto at = [&](const char* key) {
    const auto it = loaded.places.find(key);
    return it == loaded.places.end() ? std::string() : it->second + ": ";
  };
  // The groups the daemon looks up at start: the socket's (unless systemd passes the socket) and
  // the one that may control.
  if (const GroupLookup g = look_up_group(c.socket_group, "socket.group"); !g.error.empty()) {
    errors.push_back(at("socket.group") + g.error);
  }
  if (const GroupLookup g = look_up_group(c.socket_control_group, "socket.control_group"); !g.error.empty()) {
    errors.push_back(at(loaded.places.count("socket.control_group") ? "socket.control_group" : "socket.group") +
                     g.error);
  }
  return errors;
}

}  // namespace sdh::daemon
