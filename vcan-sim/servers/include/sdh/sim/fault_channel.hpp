// SPDX-License-Identifier: Apache-2.0
#pragma once
// Fault injection as a ByteChannel decorator: wraps any channel (either end of a link) and
// damages the bytes passing through at seeded, per-byte rates: drops, duplicates, corrupts, or
// stalls the stream for a while (delaying every byte behind the stalled one, as a byte stream
// must). A silence window makes the link carry nothing either way: the hand stops answering.
// The same seed gives the same faults. No allocation, no exceptions.

#include "sdh/link/byte_channel.hpp"
#include "sdh/link/byte_queue.hpp"
#include "sdh/sim/fault_random.hpp"

#include <cstdint>

namespace sdh::sim {

/// Per-byte probabilities of each fault, for one direction.
struct FaultRates {
  double drop = 0.0;
  double duplicate = 0.0;
  double corrupt = 0.0;  ///< the byte is XORed with a random non-zero value
  double delay = 0.0;    ///< the stream stalls for delay_s from this byte on
  double delay_s = 0.05;
};

struct FaultConfig {
  FaultRates outgoing{};  ///< bytes the owner send()s to the far end
  FaultRates incoming{};  ///< bytes from the far end the owner receive()s
  std::uint64_t seed = 1;
  TimeWindow silence{};
};

struct FaultCounters {
  std::uint64_t dropped = 0;
  std::uint64_t duplicated = 0;
  std::uint64_t corrupted = 0;
  std::uint64_t delays = 0;    ///< stalls started
  std::uint64_t silenced = 0;  ///< bytes lost in the silence window
};

class FaultChannel final : public link::ByteChannel {
 public:
  static constexpr std::size_t kQueueBytes = 4096;

  /// `inner` must outlive the decorator; the decorator services it.
  FaultChannel(link::ByteChannel& inner, const FaultConfig& config);

  /// The clock delays and the silence window are measured on; call before each service().
  void set_time(double now_s) { now_s_ = now_s; }
  /// Replaces the silence window, e.g. to open one now that lasts until further notice.
  void set_silence(TimeWindow window) { config_.silence = window; }
  const TimeWindow& silence() const { return config_.silence; }
  /// Whether the rates damage bytes (they do from the start); the silence window acts either way.
  void set_rates_active(bool active) { rates_active_ = active; }
  bool rates_active() const { return rates_active_; }

  std::size_t receive(std::span<std::uint8_t> out) override;
  std::size_t send(std::span<const std::uint8_t> bytes) override;
  /// Passes the owner's damaged bytes on, services `inner` and damages what it received.
  void service() override;
  bool connected() const override { return inner_.connected(); }

  const FaultCounters& counters() const { return counters_; }

 private:
  /// One direction's bytes after the damage, held while the stream is stalled.
  struct Stage {
    link::ByteQueue<kQueueBytes> bytes;
    double stalled_until_s = 0.0;
  };

  void pass(std::uint8_t byte, Stage& stage, const FaultRates& rates);

  link::ByteChannel& inner_;
  FaultConfig config_;
  FaultRandom random_;
  double now_s_ = 0.0;
  bool rates_active_ = true;
  Stage outgoing_;
  Stage incoming_;
  FaultCounters counters_{};
};

}  // namespace sdh::sim
