// SocketCAN transport: a Linux raw CAN socket (PF_CAN, SOCK_RAW, CAN_RAW) bound to one
// interface by name.
//
// open() (setup time, not the RT path; never throws) creates the socket, non-blocking, and
// sets: the receive filters (CAN_RAW_FILTER; none given: every data frame), the error mask
// (CAN_RAW_ERR_FILTER; default all classes, so the controller state can be followed), CAN
// FD frames (CAN_RAW_FD_FRAMES) when asked for and the interface MTU is CANFD_MTU, receive
// timestamps (SO_TIMESTAMPNS: CLOCK_REALTIME ns taken by the kernel at reception) and the
// receive-queue drop counter (SO_RXQ_OVFL). Error frames received update
// controller_state() (can_controller_state.hpp rules) and error_counters(), and are also
// returned by receive() so the caller can log them.
//
// send(): one write with MSG_DONTWAIT; ENOBUFS (the interface's qdisc / TX queue is full)
// → kNoBuffers, EAGAIN (the socket's send buffer is full) → kWouldBlock — the frame is not
// sent in either case and the caller's policy decides (CanOutbox); ENETDOWN / ENXIO /
// ENODEV → kDown; an FD frame without FD enabled → kNotSupported. receive(): recvmsg with
// MSG_DONTWAIT. Both are noexcept and allocate nothing. One thread may send while another
// receives (the kernel socket is thread-safe; the counters are per direction), but
// controller_state() is written by the receiving thread.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

#include "ringguard/bus/can_transport.hpp"

namespace ringguard::bus {

struct SocketCanOptions {
  std::string_view interface;             ///< e.g. "vcan0", "can0" (≤ 15 characters)
  std::span<const CanFilter> filters{};   ///< empty: every data frame
  std::uint32_t error_mask{kCanErrMask};  ///< error classes to receive; 0: none
  bool enable_fd{false};                  ///< CAN FD frames when the interface MTU allows
  bool receive_own{false};                ///< also receive this socket's own frames
  int send_buffer_bytes{0};               ///< SO_SNDBUF; 0: the system default
};

/// Why open() failed (last_errno() has the errno).
enum class SocketCanError : std::uint8_t {
  kOk = 0,
  kInterfaceName,    ///< empty or longer than 15 characters
  kNoSuchInterface,  ///< if_nametoindex failed
  kSocket,           ///< socket(PF_CAN, SOCK_RAW, CAN_RAW) failed (no CAN support?)
  kOption,           ///< a setsockopt failed (filters, error mask, timestamps, …)
  kBind,             ///< bind failed
  kTooManyFilters,   ///< more than kMaxFilters
};
[[nodiscard]] const char* socketcan_error_name(SocketCanError e) noexcept;

class SocketCan final : public CanTransport {
 public:
  static constexpr std::size_t kMaxFilters = 64;

  SocketCan() noexcept = default;
  ~SocketCan() override;

  /// Opens and binds (closes a previously open socket first).
  [[nodiscard]] SocketCanError open(const SocketCanOptions& options) noexcept;
  void close() noexcept;
  [[nodiscard]] bool is_open() const noexcept { return fd_ >= 0; }
  /// errno of the last failed open/send/receive (0 if none).
  [[nodiscard]] int last_errno() const noexcept { return errno_; }
  /// Whether CAN FD frames are enabled (asked for and the interface is FD capable).
  [[nodiscard]] bool fd_enabled() const noexcept { return fd_enabled_; }
  /// The socket descriptor (poll / epoll in the caller's event loop), −1 when closed.
  [[nodiscard]] int native_handle() const noexcept { return fd_; }

  TxStatus send(const CanFrame& f) noexcept override;
  RxStatus receive(TimedFrame& out) noexcept override;
  /// Waits up to `timeout_ms` for a frame to read (poll). Not for the RT thread.
  [[nodiscard]] bool wait_readable(int timeout_ms) noexcept;

  [[nodiscard]] ControllerState controller_state() const noexcept override { return state_; }
  [[nodiscard]] const ErrorFrameCounters& error_counters() const noexcept override {
    return errors_;
  }
  [[nodiscard]] const TransportCounters& counters() const noexcept override { return counters_; }

 private:
  int fd_{-1};
  int errno_{0};
  bool fd_enabled_{false};
  std::uint32_t last_drop_count_{0};
  ControllerState state_{ControllerState::kErrorActive};
  ErrorFrameCounters errors_{};
  TransportCounters counters_{};
};

}  // namespace ringguard::bus
