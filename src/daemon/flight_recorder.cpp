// SPDX-License-Identifier: Apache-2.0
#include "flight_recorder.hpp"

#include <algorithm>

namespace sdh::daemon {

const char* to_string(DumpCause cause) {
  switch (cause) {
    case DumpCause::fault: return "fault";
    case DumpCause::object_lost: return "object_lost";
    case DumpCause::request: return "request";
  }
  return "unknown";
}

FlightRecorder::FlightRecorder(std::size_t capacity)
    : capacity_(std::max<std::size_t>(capacity, 3)),
      // Four copies a third of the ring apart: the oldest still in the ring is at most a third
      // of it from its oldest record.
      interval_(std::max<std::size_t>(capacity_ / (kCheckpoints - 1), 1)),
      // Value-initialised: every page is written here, at start-up, not on the first ticks.
      records_(new TickRecord[capacity_]()) {}

void FlightRecorder::checkpoint(const Core& core) {
  if (any_checkpoint_ && since_checkpoint_ < interval_) return;
  Checkpoint& slot = checkpoints_[next_checkpoint_];
  slot.valid = false;  // until its record is in
  slot.core = core;    // a copy into storage that exists: no allocation
  pending_slot_ = next_checkpoint_;
  next_checkpoint_ = (next_checkpoint_ + 1) % kCheckpoints;
  since_checkpoint_ = 0;
  any_checkpoint_ = true;
}

void FlightRecorder::record(const TickRecord& record) {
  records_[head_] = record;
  head_ = (head_ + 1) % capacity_;
  if (count_ < capacity_) ++count_;
  ++since_checkpoint_;
  if (pending_slot_ < kCheckpoints) {
    checkpoints_[pending_slot_].tick = record.tick;
    checkpoints_[pending_slot_].valid = true;
    pending_slot_ = kCheckpoints;
  }
}

bool FlightRecorder::freeze(DumpCause cause, std::optional<std::uint64_t> request_id) {
  if (!recording()) {
    ++missed_dumps_;
    return false;
  }
  // A copy taken for a record that never came is no start.
  if (pending_slot_ < kCheckpoints) checkpoints_[pending_slot_].valid = false;
  pending_slot_ = kCheckpoints;
  cause_ = cause;
  request_id_ = request_id;
  state_.store(kFrozen, std::memory_order_release);  // publishes the ring to the socket thread
  return true;
}

std::optional<FlightRecorder::Start> FlightRecorder::replay_start() const {
  if (count_ == 0) return std::nullopt;
  const std::uint64_t oldest = record(0).tick;
  const Checkpoint* best = nullptr;
  for (const Checkpoint& c : checkpoints_) {
    if (c.valid && c.core && c.tick >= oldest && (!best || c.tick < best->tick)) best = &c;
  }
  for (std::size_t i = 0; i < count_; ++i) {
    const TickRecord& r = record(i);
    if (best && r.tick == best->tick) return Start{i, &*best->core};
    if ((r.flags & kStepped) && (r.flags & kFreshCore)) return Start{i, nullptr};
  }
  return std::nullopt;
}

void FlightRecorder::release() {
  head_ = 0;
  count_ = 0;
  for (Checkpoint& c : checkpoints_) c.valid = false;
  next_checkpoint_ = 0;
  since_checkpoint_ = 0;
  any_checkpoint_ = false;
  pending_slot_ = kCheckpoints;
  state_.store(kRecording, std::memory_order_release);  // the ring is the real-time thread's again
}

}  // namespace sdh::daemon
