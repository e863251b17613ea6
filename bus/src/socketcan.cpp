#include "ringguard/bus/socketcan.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>

#include "ringguard/bus/can_controller_state.hpp"

namespace ringguard::bus {

// Our frame layout restates the kernel's: keep them equal.
static_assert(kCanEffFlag == CAN_EFF_FLAG && kCanRtrFlag == CAN_RTR_FLAG &&
              kCanErrFlag == CAN_ERR_FLAG && kCanSffMask == CAN_SFF_MASK &&
              kCanEffMask == CAN_EFF_MASK && kCanErrMask == CAN_ERR_MASK);
static_assert(kCanFdBrs == CANFD_BRS && kCanFdEsi == CANFD_ESI && kCanFdFdf == CANFD_FDF);
static_assert(kCanMaxLen == CAN_MAX_DLEN && kCanFdMaxLen == CANFD_MAX_DLEN);
static_assert(kCanErrTxTimeout == CAN_ERR_TX_TIMEOUT && kCanErrLostArb == CAN_ERR_LOSTARB &&
              kCanErrCrtl == CAN_ERR_CRTL && kCanErrProt == CAN_ERR_PROT &&
              kCanErrTrx == CAN_ERR_TRX && kCanErrAck == CAN_ERR_ACK &&
              kCanErrBusOff == CAN_ERR_BUSOFF && kCanErrBusError == CAN_ERR_BUSERROR &&
              kCanErrRestarted == CAN_ERR_RESTARTED && kCanErrCnt == CAN_ERR_CNT);
static_assert(kCanErrCrtlRxOverflow == CAN_ERR_CRTL_RX_OVERFLOW &&
              kCanErrCrtlTxOverflow == CAN_ERR_CRTL_TX_OVERFLOW &&
              kCanErrCrtlRxWarning == CAN_ERR_CRTL_RX_WARNING &&
              kCanErrCrtlTxWarning == CAN_ERR_CRTL_TX_WARNING &&
              kCanErrCrtlRxPassive == CAN_ERR_CRTL_RX_PASSIVE &&
              kCanErrCrtlTxPassive == CAN_ERR_CRTL_TX_PASSIVE &&
              kCanErrCrtlActive == CAN_ERR_CRTL_ACTIVE && kCanErrDlc == CAN_ERR_DLC);
static_assert(sizeof(can_filter) == sizeof(CanFilter) &&
              offsetof(can_filter, can_mask) == offsetof(CanFilter, mask));

const char* socketcan_error_name(SocketCanError e) noexcept {
  switch (e) {
    case SocketCanError::kOk:
      return "ok";
    case SocketCanError::kInterfaceName:
      return "interface_name";
    case SocketCanError::kNoSuchInterface:
      return "no_such_interface";
    case SocketCanError::kSocket:
      return "socket";
    case SocketCanError::kOption:
      return "option";
    case SocketCanError::kBind:
      return "bind";
    case SocketCanError::kTooManyFilters:
      return "too_many_filters";
  }
  return "unknown";
}

SocketCan::~SocketCan() { close(); }

void SocketCan::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  fd_enabled_ = false;
}

SocketCanError SocketCan::open(const SocketCanOptions& o) noexcept {
  close();
  errno_ = 0;
  state_ = ControllerState::kErrorActive;
  errors_ = {};
  counters_ = {};
  last_drop_count_ = 0;
  if (o.interface.empty() || o.interface.size() >= IFNAMSIZ) return SocketCanError::kInterfaceName;
  if (o.filters.size() > kMaxFilters) return SocketCanError::kTooManyFilters;
  std::array<char, IFNAMSIZ> name{};
  std::memcpy(name.data(), o.interface.data(), o.interface.size());
  const unsigned index = if_nametoindex(name.data());
  if (index == 0) {
    errno_ = errno;
    return SocketCanError::kNoSuchInterface;
  }
  const int s = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (s < 0) {
    errno_ = errno;
    return SocketCanError::kSocket;
  }
  const auto fail = [&](SocketCanError e) noexcept {
    errno_ = errno;
    ::close(s);
    return e;
  };
  // Filters: the kernel's struct can_filter has our CanFilter's layout (static_assert above).
  std::array<can_filter, kMaxFilters> filters{};
  for (std::size_t i = 0; i < o.filters.size(); ++i) {
    filters[i].can_id = o.filters[i].id;
    filters[i].can_mask = o.filters[i].mask;
  }
  if (!o.filters.empty() &&
      setsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                 static_cast<socklen_t>(o.filters.size() * sizeof(can_filter))) != 0) {
    return fail(SocketCanError::kOption);
  }
  const can_err_mask_t err_mask = o.error_mask & CAN_ERR_MASK;
  if (setsockopt(s, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof(err_mask)) != 0) {
    return fail(SocketCanError::kOption);
  }
  const int own = o.receive_own ? 1 : 0;
  if (setsockopt(s, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof(own)) != 0) {
    return fail(SocketCanError::kOption);
  }
  const int on = 1;
  if (setsockopt(s, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof(on)) != 0 ||
      setsockopt(s, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof(on)) != 0) {
    return fail(SocketCanError::kOption);
  }
  if (o.send_buffer_bytes > 0 && setsockopt(s, SOL_SOCKET, SO_SNDBUF, &o.send_buffer_bytes,
                                            sizeof(o.send_buffer_bytes)) != 0) {
    return fail(SocketCanError::kOption);
  }
  bool fd_enabled = false;
  if (o.enable_fd) {
    ifreq ifr{};
    std::memcpy(ifr.ifr_name, name.data(), IFNAMSIZ);
    if (ioctl(s, SIOCGIFMTU, &ifr) == 0 && ifr.ifr_mtu == static_cast<int>(CANFD_MTU)) {
      if (setsockopt(s, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof(on)) != 0) {
        return fail(SocketCanError::kOption);
      }
      fd_enabled = true;
    }
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (bind(s, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0) {
    return fail(SocketCanError::kBind);
  }
  fd_ = s;
  fd_enabled_ = fd_enabled;
  return SocketCanError::kOk;
}

TxStatus SocketCan::send(const CanFrame& f) noexcept {
  if (fd_ < 0 || (f.fd && (!fd_enabled_ || !valid_fd_len(f.len))) ||
      (!f.fd && f.len > CAN_MAX_DLEN)) {
    ++counters_.tx_failed;
    return TxStatus::kNotSupported;
  }
  canfd_frame k{};
  k.can_id = f.can_id;
  k.len = f.len;
  k.flags = f.fd ? f.fd_flags : 0;
  std::memcpy(k.data, f.data.data(), f.len);
  const std::size_t size = f.fd ? CANFD_MTU : CAN_MTU;
  ssize_t n = 0;
  do {
    n = ::send(fd_, &k, size, MSG_DONTWAIT);
  } while (n < 0 && errno == EINTR);
  if (n == static_cast<ssize_t>(size)) {
    ++counters_.tx_frames;
    return TxStatus::kOk;
  }
  errno_ = n < 0 ? errno : EIO;
  switch (errno_) {
    case ENOBUFS:
      ++counters_.tx_no_buffers;
      return TxStatus::kNoBuffers;
    case EAGAIN:
      ++counters_.tx_would_block;
      return TxStatus::kWouldBlock;
    case ENETDOWN:
    case ENXIO:
    case ENODEV:
      ++counters_.tx_failed;
      return TxStatus::kDown;
    case EINVAL:
      ++counters_.tx_failed;
      return TxStatus::kNotSupported;
    default:
      ++counters_.tx_failed;
      return TxStatus::kError;
  }
}

RxStatus SocketCan::receive(TimedFrame& out) noexcept {
  if (fd_ < 0) return RxStatus::kError;
  canfd_frame k{};
  iovec iov{&k, sizeof(k)};
  alignas(cmsghdr)
      std::array<char, CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))>
          control{};
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control.data();
  msg.msg_controllen = control.size();
  ssize_t n = 0;
  do {
    n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
  } while (n < 0 && errno == EINTR);
  if (n < 0) {
    if (errno == EAGAIN) return RxStatus::kEmpty;
    errno_ = errno;
    ++counters_.rx_errors;
    return RxStatus::kError;
  }
  if (n != static_cast<ssize_t>(CAN_MTU) && n != static_cast<ssize_t>(CANFD_MTU)) {
    errno_ = EPROTO;  // a short read: not a frame
    ++counters_.rx_errors;
    return RxStatus::kError;
  }
  std::int64_t t = -1;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SO_TIMESTAMPNS) {
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(c), sizeof(ts));
      t = static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      std::uint32_t drops = 0;
      std::memcpy(&drops, CMSG_DATA(c), sizeof(drops));
      counters_.rx_dropped += static_cast<std::uint32_t>(drops - last_drop_count_);
      last_drop_count_ = drops;
    }
  }
  if (t < 0) {  // no kernel timestamp: take the receive time here
    timespec ts{};
    clock_gettime(CLOCK_REALTIME, &ts);
    t = static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
  }
  out.time_ns = t;
  CanFrame& f = out.frame;
  f = CanFrame{};
  f.can_id = k.can_id;
  f.fd = n == static_cast<ssize_t>(CANFD_MTU);
  f.len = f.fd ? std::min<std::uint8_t>(k.len, CANFD_MAX_DLEN)
               : std::min<std::uint8_t>(k.len, CAN_MAX_DLEN);
  f.fd_flags = f.fd ? k.flags : 0;  // as the kernel gives them (CANFD_FDF included)
  std::memcpy(f.data.data(), k.data, f.len);
  ++counters_.rx_frames;
  if (f.error()) {
    state_ = update_controller_state(state_, f);
    count_error_frame(errors_, f);
  }
  return RxStatus::kOk;
}

bool SocketCan::wait_readable(int timeout_ms) noexcept {
  if (fd_ < 0) return false;
  pollfd p{fd_, POLLIN, 0};
  int r = 0;
  do {
    r = ::poll(&p, 1, timeout_ms);
  } while (r < 0 && errno == EINTR);
  return r > 0 && (p.revents & POLLIN) != 0;
}

}  // namespace ringguard::bus
