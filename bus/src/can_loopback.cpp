#include "ringguard/bus/can_loopback.hpp"

#include <algorithm>

namespace ringguard::bus {

CanLoopback::CanLoopback(CanLoopbackPair& pair, std::size_t capacity)
    : pair_(&pair), queue_(std::max<std::size_t>(capacity, 1)) {}

CanLoopbackPair::CanLoopbackPair(std::size_t capacity) : a_(*this, capacity), b_(*this, capacity) {
  a_.peer_ = &b_;
  b_.peer_ = &a_;
}

bool CanLoopback::accepts(const CanFrame& f) const noexcept {
  if (f.error()) return (f.id() & error_mask_) != 0;
  if (filter_count_ == 0) return true;
  for (std::size_t i = 0; i < filter_count_; ++i) {
    if (filter_matches(filters_[i], f.can_id)) return true;
  }
  return false;
}

bool CanLoopback::enqueue(const CanFrame& f) noexcept {
  if (count_ == queue_.size()) return false;
  TimedFrame& slot = queue_[(head_ + count_) % queue_.size()];
  slot.time_ns = pair_->time_ns();
  slot.frame = f;
  ++count_;
  return true;
}

TxStatus CanLoopback::send(const CanFrame& f) noexcept {
  if (fail_count_ > 0) {
    --fail_count_;
    if (fail_status_ == TxStatus::kNoBuffers)
      ++counters_.tx_no_buffers;
    else if (fail_status_ == TxStatus::kWouldBlock)
      ++counters_.tx_would_block;
    else if (fail_status_ != TxStatus::kOk)
      ++counters_.tx_failed;
    if (fail_status_ != TxStatus::kOk) return fail_status_;
  }
  if (f.len > (f.fd ? kCanFdMaxLen : kCanMaxLen) || (f.fd && !valid_fd_len(f.len))) {
    ++counters_.tx_failed;
    return TxStatus::kNotSupported;
  }
  if (!peer_->accepts(f)) {  // filtered out at the receiver: the bus carried it all the same
    ++counters_.tx_frames;
    return TxStatus::kOk;
  }
  if (!peer_->enqueue(f)) {
    ++counters_.tx_no_buffers;
    return TxStatus::kNoBuffers;
  }
  ++counters_.tx_frames;
  return TxStatus::kOk;
}

RxStatus CanLoopback::receive(TimedFrame& out) noexcept {
  if (count_ == 0) return RxStatus::kEmpty;
  out = queue_[head_];
  head_ = (head_ + 1) % queue_.size();
  --count_;
  ++counters_.rx_frames;
  if (out.frame.error()) {
    state_ = update_controller_state(state_, out.frame);
    count_error_frame(errors_, out.frame);
  }
  return RxStatus::kOk;
}

bool CanLoopback::set_filters(std::span<const CanFilter> filters) noexcept {
  if (filters.size() > kMaxFilters) return false;
  std::copy(filters.begin(), filters.end(), filters_.begin());
  filter_count_ = filters.size();
  return true;
}

void CanLoopback::fail_next_sends(std::size_t n, TxStatus status) noexcept {
  fail_count_ = n;
  fail_status_ = status;
}

bool CanLoopback::inject(const CanFrame& f) noexcept { return accepts(f) && enqueue(f); }

}  // namespace ringguard::bus
