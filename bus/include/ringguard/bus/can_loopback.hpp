// In-process CAN for tests without SocketCAN: a pair of endpoints (CanTransport) joined by
// a wire; each endpoint receives what the other sends, never its own frames (SocketCAN's
// default for two sockets).
//
// Capacity: each direction holds at most `capacity` frames that the receiving endpoint has
// not read yet. They stand for the sender's transmit queue: a send into a full direction
// returns TxStatus::kNoBuffers (ENOBUFS) and the frame is lost, so tests drive the ENOBUFS
// policy of CanOutbox by not reading. fail_next_sends() makes sends fail with any status.
//
// Filters and the error mask behave as on a SocketCAN raw socket (can_transport.hpp
// CanFilter): a frame the receiving endpoint's filters reject is not queued (and takes no
// capacity). inject() puts a frame — typically an error frame (make_error_frame) — into an
// endpoint's receive queue as its controller would report it; error frames update that
// endpoint's controller_state() when it receives them.
//
// Receive timestamps come from the pair's time (set_time_ns; 0 by default): the time of the
// send. Single-threaded: one thread uses both endpoints (tests). Memory is allocated at
// construction; send/receive allocate nothing.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "ringguard/bus/can_transport.hpp"

namespace ringguard::bus {

class CanLoopbackPair;

class CanLoopback final : public CanTransport {
 public:
  static constexpr std::size_t kMaxFilters = 16;

  TxStatus send(const CanFrame& f) noexcept override;
  RxStatus receive(TimedFrame& out) noexcept override;
  [[nodiscard]] ControllerState controller_state() const noexcept override { return state_; }
  [[nodiscard]] const ErrorFrameCounters& error_counters() const noexcept override {
    return errors_;
  }
  [[nodiscard]] const TransportCounters& counters() const noexcept override { return counters_; }

  /// Replaces the receive filters (at most kMaxFilters; false and unchanged beyond that).
  /// Empty: every data frame passes.
  bool set_filters(std::span<const CanFilter> filters) noexcept;
  /// Error classes this endpoint receives (0: none). Default: all (kCanErrMask).
  void set_error_mask(std::uint32_t mask) noexcept { error_mask_ = mask; }
  /// The next `n` sends return `status` without sending anything.
  void fail_next_sends(std::size_t n, TxStatus status) noexcept;
  /// Queues `f` for this endpoint's own receive(), subject to its filters / error mask.
  /// False when the queue is full or the frame is filtered out.
  bool inject(const CanFrame& f) noexcept;
  /// Frames waiting in this endpoint's receive queue.
  [[nodiscard]] std::size_t pending() const noexcept { return count_; }

 private:
  friend class CanLoopbackPair;
  CanLoopback(CanLoopbackPair& pair, std::size_t capacity);
  [[nodiscard]] bool accepts(const CanFrame& f) const noexcept;
  bool enqueue(const CanFrame& f) noexcept;

  CanLoopbackPair* pair_;
  CanLoopback* peer_{nullptr};
  std::vector<TimedFrame> queue_;  // ring buffer of received frames, sized at construction
  std::size_t head_{0};
  std::size_t count_{0};
  std::array<CanFilter, kMaxFilters> filters_{};
  std::size_t filter_count_{0};
  std::uint32_t error_mask_{kCanErrMask};
  std::size_t fail_count_{0};
  TxStatus fail_status_{TxStatus::kOk};
  ControllerState state_{ControllerState::kErrorActive};
  ErrorFrameCounters errors_{};
  TransportCounters counters_{};
};

class CanLoopbackPair {
 public:
  /// `capacity` ≥ 1 frames per direction.
  explicit CanLoopbackPair(std::size_t capacity = 64);
  CanLoopbackPair(const CanLoopbackPair&) = delete;
  CanLoopbackPair& operator=(const CanLoopbackPair&) = delete;

  [[nodiscard]] CanLoopback& a() noexcept { return a_; }
  [[nodiscard]] CanLoopback& b() noexcept { return b_; }
  void set_time_ns(std::int64_t t) noexcept { time_ns_ = t; }
  [[nodiscard]] std::int64_t time_ns() const noexcept { return time_ns_; }

 private:
  std::int64_t time_ns_{0};
  CanLoopback a_;
  CanLoopback b_;
};

}  // namespace ringguard::bus
