// SPDX-License-Identifier: Apache-2.0
#pragma once
// A fixed-capacity FIFO of bytes for one thread: what a link has received and not yet parsed,
// or has to send and not yet sent. Never allocates after construction; full means full.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace sdh::link {

template <std::size_t Capacity>
class ByteQueue {
  static_assert(Capacity > 0 && (Capacity & (Capacity - 1)) == 0, "capacity must be a power of two");

 public:
  static constexpr std::size_t capacity() { return Capacity; }
  std::size_t size() const { return tail_ - head_; }
  std::size_t free_space() const { return Capacity - size(); }
  bool empty() const { return size() == 0; }

  /// Appends as many of `bytes` as fit; returns how many did.
  std::size_t push(std::span<const std::uint8_t> bytes) {
    const std::size_t n = std::min(bytes.size(), free_space());
    for (std::size_t i = 0; i < n; ++i) data_[(tail_ + i) & kMask] = bytes[i];
    tail_ += n;
    return n;
  }

  /// The byte `i` places from the front; `i` must be below size().
  std::uint8_t operator[](std::size_t i) const { return data_[(head_ + i) & kMask]; }

  /// Copies up to out.size() bytes from the front without removing them; returns how many.
  std::size_t peek(std::span<std::uint8_t> out) const {
    const std::size_t n = std::min(out.size(), size());
    for (std::size_t i = 0; i < n; ++i) out[i] = (*this)[i];
    return n;
  }

  /// Removes up to `n` bytes from the front.
  void drop(std::size_t n) { head_ += std::min(n, size()); }

  /// Moves up to out.size() bytes from the front into `out`; returns how many.
  std::size_t pop(std::span<std::uint8_t> out) {
    const std::size_t n = peek(out);
    drop(n);
    return n;
  }

  void clear() { head_ = tail_ = 0; }

 private:
  static constexpr std::size_t kMask = Capacity - 1;
  std::array<std::uint8_t, Capacity> data_{};
  // Free-running indices: their difference is the size, and wrap-around is harmless.
  std::size_t head_ = 0;
  std::size_t tail_ = 0;
};

}  // namespace sdh::link
