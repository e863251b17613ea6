// The CAN controller's fault-confinement state (ISO 11898-1 §12) as SocketCAN reports it in
// error frames (linux/can/error.h), and the pure function that folds one error frame into
// it. No Linux header needed: the bit values are restated here and checked against the
// kernel header in socketcan.cpp.
//
// Rules of update_controller_state(prev, f) for an error frame f (class = f.id()):
//   CAN_ERR_BUSOFF (0x040) in the class          → kBusOff
//   else CAN_ERR_RESTARTED (0x100)                → kErrorActive (the controller restarted)
//   else CAN_ERR_CRTL (0x004) with data[1]:
//        CAN_ERR_CRTL_RX/TX_PASSIVE (0x10/0x20)   → kErrorPassive
//        CAN_ERR_CRTL_RX/TX_WARNING (0x04/0x08)   → kErrorWarning
//        CAN_ERR_CRTL_ACTIVE (0x40)               → kErrorActive
//        (several bits: the worst wins; none of these: unchanged)
//   else CAN_ERR_CNT (0x200) with the counters data[6] (TX) / data[7] (RX), the larger e:
//        e ≥ 128 → kErrorPassive, e ≥ 96 → kErrorWarning, else kErrorActive
//   otherwise (lost arbitration, protocol violation, no ACK, …) → unchanged.
// A frame that is not an error frame leaves the state unchanged. Pure, noexcept.
#pragma once

#include <cstdint>

#include "ringguard/bus/can_frame.hpp"

namespace ringguard::bus {

enum class ControllerState : std::uint8_t {
  kErrorActive = 0,   ///< normal: error counters < 96
  kErrorWarning = 1,  ///< a counter ≥ 96: still sending, the bus is troubled
  kErrorPassive = 2,  ///< a counter ≥ 128: sends passive error flags only
  kBusOff = 3,        ///< TX counter > 255: the controller takes no part in the bus
};
[[nodiscard]] const char* controller_state_name(ControllerState s) noexcept;

// Error classes (can_id bits of an error frame) and controller-problem bits (data[1]).
inline constexpr std::uint32_t kCanErrTxTimeout = 0x001U;
inline constexpr std::uint32_t kCanErrLostArb = 0x002U;
inline constexpr std::uint32_t kCanErrCrtl = 0x004U;
inline constexpr std::uint32_t kCanErrProt = 0x008U;
inline constexpr std::uint32_t kCanErrTrx = 0x010U;
inline constexpr std::uint32_t kCanErrAck = 0x020U;
inline constexpr std::uint32_t kCanErrBusOff = 0x040U;
inline constexpr std::uint32_t kCanErrBusError = 0x080U;
inline constexpr std::uint32_t kCanErrRestarted = 0x100U;
inline constexpr std::uint32_t kCanErrCnt = 0x200U;
inline constexpr std::uint8_t kCanErrCrtlRxOverflow = 0x01U;
inline constexpr std::uint8_t kCanErrCrtlTxOverflow = 0x02U;
inline constexpr std::uint8_t kCanErrCrtlRxWarning = 0x04U;
inline constexpr std::uint8_t kCanErrCrtlTxWarning = 0x08U;
inline constexpr std::uint8_t kCanErrCrtlRxPassive = 0x10U;
inline constexpr std::uint8_t kCanErrCrtlTxPassive = 0x20U;
inline constexpr std::uint8_t kCanErrCrtlActive = 0x40U;
inline constexpr std::uint8_t kCanErrDlc = 8;  ///< payload length of an error frame

/// The state after error frame `f` (rules in the file comment).
[[nodiscard]] ControllerState update_controller_state(ControllerState prev,
                                                      const CanFrame& f) noexcept;

/// An error frame as a driver sends it: class bits `error_class`, CAN_ERR_DLC bytes.
[[nodiscard]] CanFrame make_error_frame(std::uint32_t error_class, std::uint8_t crtl = 0,
                                        std::uint8_t tx_errors = 0,
                                        std::uint8_t rx_errors = 0) noexcept;

/// Error-frame bookkeeping a transport keeps beside the state (since open / construction).
struct ErrorFrameCounters {
  std::uint64_t error_frames{0};  ///< every error frame received
  std::uint64_t bus_off{0};       ///< frames with CAN_ERR_BUSOFF
  std::uint64_t restarted{0};     ///< frames with CAN_ERR_RESTARTED
  std::uint64_t controller{0};    ///< frames with CAN_ERR_CRTL
  std::uint64_t protocol{0};      ///< frames with CAN_ERR_PROT or CAN_ERR_BUSERROR
  std::uint64_t no_ack{0};        ///< frames with CAN_ERR_ACK
  std::uint64_t lost_arbitration{0};
  std::uint64_t other{0};  ///< error frames with none of the classes above
};

/// Counts `f` (an error frame) into `c`.
void count_error_frame(ErrorFrameCounters& c, const CanFrame& f) noexcept;

}  // namespace ringguard::bus
