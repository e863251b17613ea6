// The CAN transport interface: what the guard's CAN adapters (CanOutbox, the input reader,
// the replayer) need from a bus. Implementations: SocketCan (socketcan.hpp, a Linux raw
// socket) and CanLoopback (can_loopback.hpp, in process, for tests without CAN).
//
// Contract of every implementation: send() and receive() never block, never allocate,
// never throw; they return a status. Error frames received are passed to the caller like
// any frame (CanFrame::error()) and folded into controller_state() and error_counters()
// (can_controller_state.hpp).
#pragma once

#include <cstdint>

#include "ringguard/bus/can_controller_state.hpp"
#include "ringguard/bus/can_frame.hpp"

namespace ringguard::bus {

/// What became of a frame given to send().
enum class TxStatus : std::uint8_t {
  kOk = 0,        ///< handed to the interface's transmit queue
  kNoBuffers,     ///< ENOBUFS: the interface's transmit queue is full; the frame was not sent
  kWouldBlock,    ///< EAGAIN: the socket's send buffer is full; the frame was not sent
  kNotSupported,  ///< FD frame on a classic interface, a bad length, or a closed transport
  kDown,          ///< ENETDOWN / ENXIO / ENODEV: interface down or gone
  kError,         ///< any other failure (SocketCan::last_errno() says which)
};
[[nodiscard]] const char* tx_status_name(TxStatus s) noexcept;

/// Whether a failed send may succeed later without intervention (queue full).
[[nodiscard]] constexpr bool is_queue_full(TxStatus s) noexcept {
  return s == TxStatus::kNoBuffers || s == TxStatus::kWouldBlock;
}

/// What receive() found.
enum class RxStatus : std::uint8_t {
  kOk = 0,  ///< one frame (data, remote or error frame) in the output
  kEmpty,   ///< nothing to read now
  kError,   ///< the read failed (SocketCan::last_errno()); output untouched
};

/// SocketCAN filter semantics (CAN_RAW_FILTER): a frame passes when
/// (frame.can_id & mask) == (id & mask), compared on the whole identifier word including
/// kCanEffFlag and kCanRtrFlag. With several filters a frame passes when any matches; with
/// none every data frame passes. Error frames are not filtered by these (see the error
/// mask of the implementation).
struct CanFilter {
  std::uint32_t id{0};
  std::uint32_t mask{0};
};
/// A filter that passes exactly standard data frame `id` (RTR and extended excluded).
[[nodiscard]] constexpr CanFilter exact_standard_filter(std::uint32_t id) noexcept {
  return CanFilter{id & kCanSffMask, kCanEffFlag | kCanRtrFlag | kCanSffMask};
}
[[nodiscard]] constexpr bool filter_matches(const CanFilter& flt, std::uint32_t can_id) noexcept {
  return (can_id & flt.mask) == (flt.id & flt.mask);
}

/// Frame counters of a transport (since open / construction).
struct TransportCounters {
  std::uint64_t tx_frames{0};       ///< send() kOk
  std::uint64_t tx_no_buffers{0};   ///< send() kNoBuffers
  std::uint64_t tx_would_block{0};  ///< send() kWouldBlock
  std::uint64_t tx_failed{0};       ///< send() kNotSupported, kDown, kError
  std::uint64_t rx_frames{0};       ///< receive() kOk, error frames included
  std::uint64_t rx_errors{0};       ///< receive() kError
  std::uint64_t rx_dropped{0};      ///< frames the kernel dropped for this socket (SO_RXQ_OVFL)
};

class CanTransport {
 public:
  virtual ~CanTransport() = default;
  CanTransport() = default;
  CanTransport(const CanTransport&) = delete;
  CanTransport& operator=(const CanTransport&) = delete;

  /// Queues `f` for transmission without blocking.
  virtual TxStatus send(const CanFrame& f) noexcept = 0;
  /// Takes the next received frame without blocking; `out.time_ns` is its receive time.
  virtual RxStatus receive(TimedFrame& out) noexcept = 0;
  /// The controller state as of the last error frame received.
  [[nodiscard]] virtual ControllerState controller_state() const noexcept = 0;
  [[nodiscard]] virtual const ErrorFrameCounters& error_counters() const noexcept = 0;
  [[nodiscard]] virtual const TransportCounters& counters() const noexcept = 0;
};

}  // namespace ringguard::bus
