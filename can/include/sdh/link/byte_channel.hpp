// SPDX-License-Identifier: Apache-2.0
#pragma once
// A non-blocking byte stream to one of the hand's controllers (the SDH2 joint controller or
// the DSACON32m tactile controller), whatever carries it: CAN frames on a pair of IDs, TCP, or
// memory in tests. Frame or segment boundaries carry no meaning above this interface.

#include <cstddef>
#include <cstdint>
#include <span>

namespace sdh::link {

class ByteChannel {
 public:
  virtual ~ByteChannel() = default;

  /// Moves bytes received so far into `out`; returns how many (0 when none are waiting).
  /// Never blocks.
  virtual std::size_t receive(std::span<std::uint8_t> out) = 0;

  /// Queues `bytes` for sending; returns how many were taken, always a prefix (fewer when the
  /// queue is full: the caller keeps the rest and tries on a later tick). Never blocks.
  virtual std::size_t send(std::span<const std::uint8_t> bytes) = 0;

  /// Moves bytes between the queues and the wire as far as the wire allows without blocking.
  /// Called once per tick by the owner of the channel.
  virtual void service() = 0;

  /// Whether the far end is reachable as far as the transport can tell.
  virtual bool connected() const = 0;
};

}  // namespace sdh::link
