// SPDX-License-Identifier: Apache-2.0
#pragma once
// The daemon's side of the SDH2 joint controller: brings the hand up, then keeps a fresh reading
// of the seven axes and carries the core's joint targets to the firmware. Driven once per control
// tick; never blocks, never allocates after construction.
//
// Bring-up (again after every reconnect) reads and sets up, and moves nothing: resync, `ver`,
// the limits (`p_min`, `p_max`, `vlim`, `alim`), the firmware's present targets (`p`, so that a
// grasp it holds from before a restart is kept exactly), the axes' positions and power, then the
// pose controller (`con=0`), the ramp profile (`vp=1`) and move velocities and accelerations
// within the limits, which only shape moves still to come. Axes found powered with the base at
// the opposed posture (a daemon restarted while the hand works) are ready at once; otherwise
// nothing is commanded until prepare() is called for an operator's command: `power` on every
// axis, then the base rotation to 90° (`p` + `m`) when it is not there. Bring-up starts again
// after a reconnect and after kSilentCyclesForBringup requests in a row got no reply (a hand
// that reset may have lost its settings). Commands the firmware implements in binary go in
// binary, the rest in ASCII, as Schunk's library sends them, so a real hand answers everything.
//
// Once up, at most one request is on the line, and each leaves as soon as the reply before it
// has come: `pos`, or when the axes are ready and the targets have changed since they were last
// sent, `p`, then `m` once the firmware has taken that `p`, then `pos` again. A refusal holds
// targets back until the caller has taken it (take_hand_error). Targets are a mailbox: only the
// latest is ever sent, so a slow link delays motion but never replays stale targets; hold() and every bring-up empty it, so nothing waiting goes out
// after a fault or a reconnect, not even the `m` of a `p` that was on the line when hold() came.

#include "joint_reading_gate.hpp"
#include "link_phase.hpp"
#include "pace.hpp"

#include "sdh/link/byte_channel.hpp"
#include "sdh/link/sdh2_exchange.hpp"
#include "sdh/sdh_axes.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace sdh::daemon {

struct JointLinkConfig {
  sdh2::ExchangeConfig exchange{};
  /// Velocity and acceleration of every coordinated move (`v`, `a`), clamped to the hand's own
  /// limits (`vlim`, `alim`). The core paces closing and turning itself with small target steps;
  /// these only bound how fast each step is carried out.
  double finger_velocity_deg_s = 60.0;
  double finger_acceleration_deg_s2 = 1500.0;
  double base_velocity_deg_s = 20.0;
  double base_acceleration_deg_s2 = 100.0;
  /// The base rotation counts as opposed within this of 90°; prepare() moves it there otherwise.
  double base_tolerance_deg = 1.0;
};

/// Something the firmware refused: which request, and its return code.
struct HandError {
  sdh2::Command command = sdh2::Command::ver;
  sdh2::ReturnCode code = sdh2::ReturnCode::ok;
};

struct JointLinkCounters {
  std::uint64_t bringups = 0;         ///< bring-ups started (the first and every reconnect)
  std::uint64_t exchanges = 0;        ///< requests answered by the hand (refusals included)
  std::uint64_t readings = 0;         ///< `pos` replies believed (JointReadingGate)
  std::uint64_t target_writes = 0;    ///< `p` + `m` cycles completed
  std::uint64_t hand_errors = 0;      ///< requests the firmware refused
  std::uint64_t failed_requests = 0;  ///< requests that got no reply after every attempt
  /// `m` replies whose duration was no time at all (negative, not finite) or longer than any
  /// move the daemon commands: the next targets did not wait for them.
  std::uint64_t implausible_durations = 0;
};

/// Longer than any move the daemon commands: the base's 90° at its 20 °/s take 4.5 s, a finger
/// crosses its 180° range at 60 °/s in 3 s.
constexpr double kLongestMove_s = 10.0;

/// Requests in a row without a reply (each after all its attempts) that start a new bring-up.
constexpr int kSilentCyclesForBringup = 3;

class JointLink {
 public:
  explicit JointLink(const JointLinkConfig& config = {});

  /// Handles replies and puts the requests they lead to on the line, then (with `start_cycle`)
  /// the next cycle when the line is free. `now_s` is monotonic. Called at the control tick and
  /// between ticks at the link's service rate, so that each request leaves as soon as the reply
  /// before it has come; the control tick calls it first without `start_cycle`, so that targets
  /// the core computes then find the line free.
  void poll(double now_s, link::ByteChannel& channel, bool start_cycle = true);

  /// The latest targets for the four modelled axes; sent when the link is up and they differ from
  /// what was sent last. The other axes keep what the firmware held at bring-up (the base at 90°).
  void set_targets(const OpposedJoints& targets);
  /// Forgets targets not yet moved to: the hand keeps what it last moved to.
  /// Also abandons a prepare() under way, whose remaining requests then do not go out.
  void hold();
  /// For an operator's command: powers the axes and turns the base to the opposed posture, when
  /// they are off and the link is up. Targets set meanwhile wait until the axes are ready.
  void prepare();
  AxesState axes() const { return axes_; }
  /// Targets set are still on their way: not yet sent (a move still under way holds them back),
  /// or their `m` not yet answered.
  bool targets_pending() const;
  /// What the firmware holds now, axes 1, 2, 5, 6: the last targets it took with `m`, or those
  /// read at bring-up.
  const OpposedJoints& firmware_targets() const { return have_sent_ ? sent_ : held_targets_; }

  LinkPhase phase() const { return phase_; }
  /// The firmware's version text, once `ver` has been answered.
  std::string_view version() const { return {version_.data(), version_length_}; }
  const SdhAxesDeg& min_angles_deg() const { return min_deg_; }
  const SdhAxesDeg& max_angles_deg() const { return max_deg_; }
  /// The targets the firmware held at bring-up, axes 1, 2, 5, 6 in the planar model: what a
  /// grasp from before a restart is held with.
  const OpposedJoints& held_targets() const { return held_targets_; }

  /// The latest reading believed and when it arrived; nullopt before the first.
  const std::optional<SdhAxesDeg>& angles_deg() const { return angles_deg_; }
  double reading_s() const { return reading_s_; }

  /// The refusal that came in since the last call, if any (then forgotten).
  std::optional<HandError> take_hand_error();

  const JointLinkCounters& counters() const { return counters_; }
  const TargetsProgress& progress() const { return progress_; }
  const sdh2::Exchange& exchange() const { return exchange_; }
  /// The readings not believed: how many, the latest, and how many of the last few.
  const JointReadingGate& reading_gate() const { return reading_gate_; }

 private:
  enum class Step : std::uint8_t {
    ver,
    p_min,
    p_max,
    vlim,
    alim,
    held_targets,
    position,
    power_state,
    controller,
    profile,
    velocities,
    accelerations,
    done,
  };

  void begin_bringup();
  void submit_step();
  void on_result(const sdh2::Result& result, double now_s);
  /// Takes a bring-up reply; false when it is unusable.
  bool take_bringup_reply(const sdh2::Reply& reply);
  void bringup_failed(double now_s);
  void submit_cycle(double now_s);
  /// `m`'s answer: when the move it started ends.
  void take_move_duration(const sdh2::Reply& reply, double now_s);
  /// After each exchange poll: a `p` of targets that has just gone on the line.
  void note_targets_sent();
  /// Takes a `pos` reply's angles when the gate believes them.
  void take_reading(const SdhAxesDeg& angles, double now_s);
  /// What the hand may be doing now: moving at its moves' velocities from the last targets it
  /// moved to towards the latest written, while a move may be under way (targets on their way,
  /// the last `m`'s duration not yet over, the base turning); else still.
  JointReadingGate::Motion possible_motion(double now_s) const;
  /// The base's angle at the last reading is the opposed posture's.
  bool base_opposed() const;

  JointLinkConfig config_;
  sdh2::Exchange exchange_;
  LinkPhase phase_ = LinkPhase::down;
  bool was_connected_ = false;
  Step step_{};               ///< the bring-up step outstanding
  double retry_at_s_ = -1.0;  ///< a failed bring-up starts again then; negative: none waiting

  std::array<char, 32> version_{};
  std::size_t version_length_ = 0;
  SdhAxesDeg min_deg_{};
  SdhAxesDeg max_deg_{};
  SdhAxesDeg velocity_limits_deg_s_{};
  SdhAxesDeg acceleration_limits_deg_s2_{};
  SdhAxesDeg move_velocities_deg_s_{};  ///< as set at bring-up (`v`)
  /// All seven axes as they will be written: the held axes, the base, and the core's targets.
  SdhAxesDeg command_deg_{};
  /// All seven axes as the last `m` the firmware took (or the bring-up found) moved them to.
  SdhAxesDeg moved_command_deg_{};
  OpposedJoints held_targets_{};
  bool all_powered_ = false;  ///< every axis powered, by the bring-up's `power` read
  AxesState axes_ = AxesState::off;
  bool power_sent_ = false;  ///< prepare(): the `power` write is on the line or answered

  OpposedJoints wanted_{};
  bool have_wanted_ = false;
  OpposedJoints sending_{};               ///< the targets of the `p` + `m` on the line
  std::uint64_t sending_generation_ = 0;  ///< their generation (TargetsProgress)
  OpposedJoints sent_{};                  ///< the targets of the last `m` the firmware took
  bool have_sent_ = false;
  double move_end_s_ = 0.0;  ///< when the move the last `m` started ends
  int silent_requests_ = 0;  ///< requests in a row that got no reply

  JointReadingGate reading_gate_;
  std::optional<SdhAxesDeg> angles_deg_;
  double reading_s_ = 0.0;
  std::optional<HandError> hand_error_;
  JointLinkCounters counters_{};
  TargetsProgress progress_{};
};

}  // namespace sdh::daemon
