// One CAN frame as ringguard handles it: classic (≤ 8 bytes) or CAN FD (≤ 64 bytes), data,
// remote (RTR) or error frame.
//
// The identifier word uses the Linux SocketCAN layout (linux/can.h) so that candump logs and
// raw sockets map onto it without translation: bits 0…28 the identifier (11 bits for a
// standard frame), bit 31 extended frame (CAN_EFF_FLAG), bit 30 remote request
// (CAN_RTR_FLAG), bit 29 error frame (CAN_ERR_FLAG; bits 0…28 are then the error class of
// linux/can/error.h and data[] its details). socketcan.cpp checks the values against the
// kernel header. No Linux header is needed to use this file.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace ringguard::bus {

inline constexpr std::uint32_t kCanEffFlag = 0x80000000U;  ///< extended (29-bit) identifier
inline constexpr std::uint32_t kCanRtrFlag = 0x40000000U;  ///< remote transmission request
inline constexpr std::uint32_t kCanErrFlag = 0x20000000U;  ///< error frame
inline constexpr std::uint32_t kCanSffMask = 0x000007FFU;  ///< standard identifier bits
inline constexpr std::uint32_t kCanEffMask = 0x1FFFFFFFU;  ///< extended identifier bits
inline constexpr std::uint32_t kCanErrMask = 0x1FFFFFFFU;  ///< error class bits

inline constexpr std::uint8_t kCanMaxLen = 8;     ///< classic payload (bytes)
inline constexpr std::uint8_t kCanFdMaxLen = 64;  ///< CAN FD payload (bytes)

inline constexpr std::uint8_t kCanFdBrs = 0x01;  ///< FD: bit-rate switch (CANFD_BRS)
inline constexpr std::uint8_t kCanFdEsi = 0x02;  ///< FD: error state indicator (CANFD_ESI)
/// FD: "this is an FD frame" (CANFD_FDF). Newer kernels (Debian's 6.1 among them) set it on
/// every FD frame they deliver, so candump prints `##5` for a BRS frame; kept as received.
inline constexpr std::uint8_t kCanFdFdf = 0x04;

struct CanFrame {
  std::uint32_t can_id{0};   ///< identifier + kCan*Flag bits (SocketCAN layout)
  std::uint8_t len{0};       ///< payload length (bytes): 0…8 classic, FD lengths up to 64
  bool fd{false};            ///< a CAN FD frame (even when len ≤ 8)
  std::uint8_t fd_flags{0};  ///< FD only: kCanFdBrs | kCanFdEsi | kCanFdFdf
  std::array<std::uint8_t, kCanFdMaxLen> data{};  ///< first `len` bytes used

  [[nodiscard]] constexpr bool extended() const noexcept { return (can_id & kCanEffFlag) != 0; }
  [[nodiscard]] constexpr bool remote() const noexcept { return (can_id & kCanRtrFlag) != 0; }
  [[nodiscard]] constexpr bool error() const noexcept { return (can_id & kCanErrFlag) != 0; }
  /// The identifier without flags (11 or 29 bits); the error class for an error frame.
  [[nodiscard]] constexpr std::uint32_t id() const noexcept {
    return error()      ? (can_id & kCanErrMask)
           : extended() ? (can_id & kCanEffMask)
                        : (can_id & kCanSffMask);
  }
  /// A classic data frame with an 11-bit identifier (what the ringguard DBC uses).
  [[nodiscard]] constexpr bool standard_data() const noexcept {
    return (can_id & (kCanEffFlag | kCanRtrFlag | kCanErrFlag)) == 0 && !fd;
  }
};

/// Frames are equal when identifier word, FD-ness, FD flags, length and the first `len`
/// bytes are (bytes beyond `len` are ignored).
[[nodiscard]] constexpr bool operator==(const CanFrame& a, const CanFrame& b) noexcept {
  if (a.can_id != b.can_id || a.len != b.len || a.fd != b.fd || a.fd_flags != b.fd_flags) {
    return false;
  }
  for (std::size_t i = 0; i < a.len && i < a.data.size(); ++i) {
    if (a.data[i] != b.data[i]) return false;
  }
  return true;
}

/// Whether `len` is a payload length CAN FD can carry (0…8, 12, 16, 20, 24, 32, 48, 64).
[[nodiscard]] constexpr bool valid_fd_len(std::uint8_t len) noexcept {
  return len <= 8 || len == 12 || len == 16 || len == 20 || len == 24 || len == 32 || len == 48 ||
         len == 64;
}

/// A frame with the time it was received or is to be sent (ns; the clock is the caller's:
/// CLOCK_REALTIME for SocketCAN receive timestamps and candump logs).
struct TimedFrame {
  std::int64_t time_ns{0};
  CanFrame frame;
};

}  // namespace ringguard::bus
