// SPDX-License-Identifier: Apache-2.0
#pragma once
// The flight recorder's ring: the core's raw Inputs and Outputs of every control tick, with what
// the tick knew of its links and faults, for the last recorder.seconds (README "Flight
// recorder"). The real-time thread owns it and writes one record a tick by copy into memory
// allocated once, at construction; it never allocates, locks or waits.
//
// Freezing, without locks: when a dump is due (a fault latched, the object lost, `dump` on the
// socket) the real-time thread stops writing and publishes the ring as frozen (a release store
// of one atomic). The socket thread sees it (acquire load), reads the ring at leisure and writes
// the file, then starts the ring afresh and hands it back (release store); the real-time thread
// sees that at its next tick (acquire load) and records again. While frozen, ticks are not
// recorded and further dumps are not taken (counted in missed_dumps): a dump covers the seconds
// before its cause, and the ring starts afresh after it, so that no record ever follows a gap.
//
// The core's state: a replay must start from the core as it was. The ring keeps copies of the
// Core (a few kB, no allocation) every checkpoint_interval ticks, taken before that tick's
// step, in kCheckpoints slots; a dump starts at the oldest checkpoint still in the ring, or at
// a record whose core was fresh (made from the configuration, at start and after a clear),
// whichever comes first. Four slots a third of the ring apart cover at least two thirds of it.

#include "faults.hpp"
#include "link_phase.hpp"

#include "sdh/core.hpp"

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>

namespace sdh::daemon {

/// Why a dump was written. Stable: the file stores the number.
enum class DumpCause : std::uint8_t { fault = 1, object_lost = 2, request = 3 };
const char* to_string(DumpCause cause);

/// TickRecord::flags.
enum TickFlag : std::uint8_t {
  kStepped = 1,    ///< the core stepped this tick (otherwise `out` is the last step's, unchanged)
  kFreshCore = 2,  ///< the core had never stepped: made from the configuration just before; the
                   ///< tick called resume_grasp(in, held_targets) first
  kResumed = 4,    ///< that resume_grasp returned true
};

/// One control tick. Only arithmetic values, enums, std::array, std::optional and fixed-size
/// Eigen vectors (whose copies copy their coefficients, no pointer inside): its bytes are its
/// value, which the dump file relies on.
struct TickRecord {
  std::uint64_t tick = 0;  ///< ControlTick's tick count
  double now_s = 0.0;
  std::uint8_t flags = 0;
  FaultSet faults{};  ///< latched after this tick's causes
  FaultSet causes{};  ///< present this tick
  LinkPhase joint_link = LinkPhase::down;
  LinkPhase tactile_link = LinkPhase::down;
  AxesState axes = AxesState::off;
  bool joints_bus_off = false;
  bool tactile_bus_off = false;
  std::int32_t queued_steps = 0;
  OpposedJoints held_targets{};  ///< with kFreshCore: the firmware's targets given to resume_grasp
  Inputs in{};
  Outputs out{};
};

class FlightRecorder {
 public:
  static constexpr std::size_t kCheckpoints = 4;

  /// `capacity` records (at least 3), allocated and touched here.
  explicit FlightRecorder(std::size_t capacity);
  FlightRecorder(const FlightRecorder&) = delete;
  FlightRecorder& operator=(const FlightRecorder&) = delete;

  // ---- The real-time thread ----
  /// Whether the ring takes records now (not frozen). Call once a tick, before the others.
  bool recording() const { return state_.load(std::memory_order_acquire) == kRecording; }
  /// Before this tick's core step, while recording: keeps a copy of the core when one is due.
  void checkpoint(const Core& core);
  /// This tick, while recording.
  void record(const TickRecord& record);
  /// Freezes the ring for a dump; false (and counted) when it is frozen already.
  bool freeze(DumpCause cause, std::optional<std::uint64_t> request_id);
  std::uint64_t missed_dumps() const { return missed_dumps_; }

  // ---- The socket thread, while frozen() ----
  bool frozen() const { return state_.load(std::memory_order_acquire) == kFrozen; }
  DumpCause cause() const { return cause_; }
  std::optional<std::uint64_t> request_id() const { return request_id_; }
  /// Records in the ring, oldest first: record(0) … record(size() - 1).
  std::size_t size() const { return count_; }
  const TickRecord& record(std::size_t i) const { return records_[(head_ + capacity_ - count_ + i) % capacity_]; }
  /// Where a replay can start: the first record that is fresh or has a checkpoint, with that
  /// checkpoint's core (none for a fresh one); none when the ring has no such record.
  struct Start {
    std::size_t index = 0;
    const Core* core = nullptr;
  };
  std::optional<Start> replay_start() const;
  /// Empties the ring and its checkpoints and hands it back to the real-time thread.
  void release();

  std::size_t capacity() const { return capacity_; }
  std::size_t checkpoint_interval() const { return interval_; }

 private:
  static constexpr std::uint8_t kRecording = 0;
  static constexpr std::uint8_t kFrozen = 1;

  struct Checkpoint {
    bool valid = false;      ///< taken, and its record is in the ring
    std::uint64_t tick = 0;  ///< the record it was taken before
    std::optional<Core> core;
  };

  std::size_t capacity_;
  std::size_t interval_;
  std::unique_ptr<TickRecord[]> records_;
  std::size_t head_ = 0;  ///< where the next record goes
  std::size_t count_ = 0;
  std::array<Checkpoint, kCheckpoints> checkpoints_{};
  std::size_t next_checkpoint_ = 0;   ///< the slot the next copy goes to
  std::size_t since_checkpoint_ = 0;  ///< records since the last copy
  bool any_checkpoint_ = false;       ///< a copy was taken since the ring started afresh
  /// The slot holding a copy taken for the record to come; kCheckpoints for none.
  std::size_t pending_slot_ = kCheckpoints;

  DumpCause cause_ = DumpCause::request;
  std::optional<std::uint64_t> request_id_;
  std::uint64_t missed_dumps_ = 0;
  std::atomic<std::uint8_t> state_{kRecording};
};

}  // namespace sdh::daemon
