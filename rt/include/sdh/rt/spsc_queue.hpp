// SPDX-License-Identifier: Apache-2.0
#pragma once
// A bounded single-producer single-consumer queue between the real-time thread and one other
// thread: fixed capacity chosen at compile time, no allocation, no locks, never blocks.
// Each side keeps its own index on its own cache line and a cached copy of the other side's,
// so the common case touches no shared cache line at all.

#include <array>
#include <atomic>
#include <cstddef>
#include <new>
#include <optional>
#include <type_traits>

namespace sdh::rt {

// 64 bytes on every x86-64 and most ARM cores; std::hardware_destructive_interference_size is
// not stable across compiler versions (GCC warns about relying on it).
constexpr std::size_t kCacheLine = 64;

template <class T, std::size_t Capacity>
class SpscQueue {
  static_assert(Capacity >= 1);
  static_assert(std::is_trivially_copyable_v<T>, "elements are copied by value across threads");

 public:
  /// Producer side. False when full: the element is not queued.
  bool try_push(const T& value) {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    const std::size_t next = advance(tail);
    if (next == head_cache_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (next == head_cache_) return false;
    }
    slots_[tail] = value;
    tail_.store(next, std::memory_order_release);
    return true;
  }

  /// Consumer side. The oldest element, or nothing when empty.
  std::optional<T> try_pop() {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_cache_) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (head == tail_cache_) return std::nullopt;
    }
    const T value = slots_[head];
    head_.store(advance(head), std::memory_order_release);
    return value;
  }

  /// Either side; exact only when the other side is idle.
  bool empty() const { return head_.load(std::memory_order_acquire) == tail_.load(std::memory_order_acquire); }
  static constexpr std::size_t capacity() { return Capacity; }

 private:
  // One slot stays free to tell full from empty.
  static constexpr std::size_t kSlots = Capacity + 1;
  static std::size_t advance(std::size_t i) { return i + 1 == kSlots ? 0 : i + 1; }

  alignas(kCacheLine) std::atomic<std::size_t> head_{0};  // written by the consumer
  alignas(kCacheLine) std::size_t tail_cache_ = 0;        // the consumer's copy of tail_
  alignas(kCacheLine) std::atomic<std::size_t> tail_{0};  // written by the producer
  alignas(kCacheLine) std::size_t head_cache_ = 0;        // the producer's copy of head_
  alignas(kCacheLine) std::array<T, kSlots> slots_{};
};

}  // namespace sdh::rt
