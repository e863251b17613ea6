// A fixed-capacity, single-producer / single-consumer queue: the RT thread pushes output
// records and guard events, a non-RT thread drains them (ARCHITECTURE.md "The real-time
// loop").
//
// Contract. Storage is allocated once, in the constructor; try_push and try_pop perform no
// heap allocation, take no lock, make no system call and never block. Exactly one thread may
// push and exactly one (other or the same) thread may pop at a time. A full queue refuses the
// item (try_push returns false): the producer counts the drop and goes on — the RT thread
// never waits for a consumer. T must be nothrow copy-assignable (records are plain values).
//
// Algorithm: the classic Lamport ring with monotonically increasing 64-bit head and tail
// indices (no wrap ambiguity, all `capacity` slots usable), acquire/release ordering on the
// indices, each index on its own cache line, and a cached copy of the other side's index so
// that the common case touches only the thread's own line.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <type_traits>

namespace ringguard::rt {

template <class T>
class SpscQueue {
  static_assert(std::is_nothrow_copy_assignable_v<T> && std::is_nothrow_default_constructible_v<T>,
                "SpscQueue holds plain records");

 public:
  /// A queue of `capacity` slots (≥ 1), all allocated here (setup time; may throw bad_alloc).
  explicit SpscQueue(std::size_t capacity)
      : capacity_(capacity == 0 ? 1 : capacity), slots_(std::make_unique<T[]>(capacity_)) {}

  SpscQueue(const SpscQueue&) = delete;
  SpscQueue& operator=(const SpscQueue&) = delete;

  /// Producer only. Copies `item` into the queue; false (nothing changed) when it is full.
  /// Performs no heap allocation, never blocks.
  [[nodiscard]] bool try_push(const T& item) noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail - head_cache_ >= capacity_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail - head_cache_ >= capacity_) return false;
    }
    slots_[tail % capacity_] = item;
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  /// Consumer only. Moves the oldest item into `out`; false (out untouched) when empty.
  /// Performs no heap allocation, never blocks.
  [[nodiscard]] bool try_pop(T& out) noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_cache_) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (head == tail_cache_) return false;
    }
    out = slots_[head % capacity_];
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  /// Items in the queue as seen from the calling thread (exact only when the other side is
  /// idle).
  [[nodiscard]] std::size_t size_approx() const noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_acquire);
    const std::uint64_t head = head_.load(std::memory_order_acquire);
    return static_cast<std::size_t>(tail - head);
  }

  [[nodiscard]] std::size_t capacity() const noexcept { return capacity_; }

 private:
  // 64 bytes: the cache line of x86-64 and most AArch64 parts (GCC warns that
  // hardware_destructive_interference_size is not ABI-stable, so it is spelled out).
  static constexpr std::size_t kLine = 64;

  const std::size_t capacity_;
  const std::unique_ptr<T[]> slots_;
  alignas(kLine) std::atomic<std::uint64_t> head_{0};  // consumer writes
  std::uint64_t tail_cache_{0};                        // consumer's copy of tail_
  alignas(kLine) std::atomic<std::uint64_t> tail_{0};  // producer writes
  std::uint64_t head_cache_{0};                        // producer's copy of head_
  char pad_[kLine - sizeof(std::uint64_t)]{};          // keep the next object off tail_'s line
};

}  // namespace ringguard::rt
