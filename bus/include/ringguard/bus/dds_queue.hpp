// The publish path's plumbing (issue 8): a bounded multi-producer queue from publish() to
// the publisher thread, and the doorbell that wakes that thread.
//
// PublishQueue<T>: D. Vyukov's bounded MPMC ring. Each slot carries a sequence number; a
// producer claims a slot with one CAS on the enqueue index, copies the sample in and
// publishes the slot with a release store; the consumer mirrors it. Storage is allocated in
// the constructor (capacity rounded up to a power of two); try_push / try_pop perform no
// heap allocation, take no lock, make no system call, never wait for another thread: a
// full queue refuses (false), an empty one returns false. A producer preempted between its
// CAS and its release store only delays the consumer at that slot (it reads "empty").
//
// Doorbell: ring() wakes the consumer blocked in wait_for(). ring() never blocks and does
// not allocate: when the bell is already pending it is one atomic exchange; otherwise it
// also releases a semaphore (a futex wake). The consumer clears the pending flag before it
// drains the queues, so a sample pushed after the drain looked at its queue always rings
// again — no lost wake-up.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <semaphore>
#include <type_traits>

namespace ringguard::bus::dds {

template <class T>
class PublishQueue {
  static_assert(std::is_trivially_copyable_v<T>, "samples are plain values");

 public:
  /// `capacity` slots (1 … 2^20, rounded up to a power of two). Setup time: allocates.
  explicit PublishQueue(std::size_t capacity) : mask_(round_up(capacity) - 1) {
    cells_ = std::make_unique<Cell[]>(mask_ + 1);
    for (std::size_t i = 0; i <= mask_; ++i) cells_[i].seq.store(i, std::memory_order_relaxed);
  }
  PublishQueue(const PublishQueue&) = delete;
  PublishQueue& operator=(const PublishQueue&) = delete;

  [[nodiscard]] std::size_t capacity() const noexcept { return mask_ + 1; }

  /// Any thread. Copies `item` in; false (nothing changed) when full.
  [[nodiscard]] bool try_push(const T& item) noexcept {
    std::size_t pos = enqueue_.load(std::memory_order_relaxed);
    Cell* cell = nullptr;
    for (;;) {
      cell = &cells_[pos & mask_];
      const std::size_t seq = cell->seq.load(std::memory_order_acquire);
      const auto diff = static_cast<std::ptrdiff_t>(seq) - static_cast<std::ptrdiff_t>(pos);
      if (diff == 0) {
        if (enqueue_.compare_exchange_weak(pos, pos + 1, std::memory_order_relaxed)) break;
      } else if (diff < 0) {
        return false;  // the slot still holds an item a lap behind: full
      } else {
        pos = enqueue_.load(std::memory_order_relaxed);
      }
    }
    cell->value = item;
    cell->seq.store(pos + 1, std::memory_order_release);
    return true;
  }

  /// Any thread (the publisher thread in the buses). Moves the oldest item into `out`;
  /// false (out untouched) when empty.
  [[nodiscard]] bool try_pop(T& out) noexcept {
    std::size_t pos = dequeue_.load(std::memory_order_relaxed);
    Cell* cell = nullptr;
    for (;;) {
      cell = &cells_[pos & mask_];
      const std::size_t seq = cell->seq.load(std::memory_order_acquire);
      const auto diff = static_cast<std::ptrdiff_t>(seq) - static_cast<std::ptrdiff_t>(pos + 1);
      if (diff == 0) {
        if (dequeue_.compare_exchange_weak(pos, pos + 1, std::memory_order_relaxed)) break;
      } else if (diff < 0) {
        return false;  // empty
      } else {
        pos = dequeue_.load(std::memory_order_relaxed);
      }
    }
    out = cell->value;
    cell->seq.store(pos + mask_ + 1, std::memory_order_release);
    return true;
  }

 private:
  struct Cell {
    std::atomic<std::size_t> seq{0};
    T value{};
  };
  static std::size_t round_up(std::size_t n) noexcept {
    if (n < 1) n = 1;
    if (n > (std::size_t{1} << 20)) n = std::size_t{1} << 20;
    std::size_t p = 1;
    while (p < n) p <<= 1;
    return p;
  }
  // A fixed line size: GCC warns that std::hardware_destructive_interference_size is not
  // ABI-stable.
  static constexpr std::size_t kLine = 64;

  std::size_t mask_;
  std::unique_ptr<Cell[]> cells_;
  alignas(kLine) std::atomic<std::size_t> enqueue_{0};
  alignas(kLine) std::atomic<std::size_t> dequeue_{0};
};

class Doorbell {
 public:
  /// Any thread; never blocks, never allocates.
  void ring() noexcept {
    if (!pending_.exchange(true, std::memory_order_acq_rel)) sem_.release();
  }
  /// Consumer only: waits until rung or `timeout` passed; clears the pending flag either way
  /// (call it, then drain). True when rung.
  bool wait_for(std::chrono::nanoseconds timeout) noexcept {
    const bool rung = sem_.try_acquire_for(timeout);
    // An RMW, not a store: it reads the newest ring's exchange and so synchronises with it —
    // the drain that follows sees every sample pushed before a ring that found the flag set.
    pending_.exchange(false, std::memory_order_acq_rel);
    return rung;
  }

 private:
  std::atomic<bool> pending_{false};
  // Counts at most the rings that found the flag clear; wait_for() takes one each time.
  std::counting_semaphore<(1 << 30)> sem_{0};
};

}  // namespace ringguard::bus::dds
