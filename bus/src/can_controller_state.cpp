#include "ringguard/bus/can_controller_state.hpp"

#include <algorithm>

namespace ringguard::bus {

const char* controller_state_name(ControllerState s) noexcept {
  switch (s) {
    case ControllerState::kErrorActive:
      return "error_active";
    case ControllerState::kErrorWarning:
      return "error_warning";
    case ControllerState::kErrorPassive:
      return "error_passive";
    case ControllerState::kBusOff:
      return "bus_off";
  }
  return "unknown";
}

ControllerState update_controller_state(ControllerState prev, const CanFrame& f) noexcept {
  if (!f.error()) return prev;
  const std::uint32_t cls = f.id();
  if ((cls & kCanErrBusOff) != 0) return ControllerState::kBusOff;
  if ((cls & kCanErrRestarted) != 0) return ControllerState::kErrorActive;
  if ((cls & kCanErrCrtl) != 0 && f.len >= 2) {
    const std::uint8_t crtl = f.data[1];
    if ((crtl & (kCanErrCrtlRxPassive | kCanErrCrtlTxPassive)) != 0) {
      return ControllerState::kErrorPassive;
    }
    if ((crtl & (kCanErrCrtlRxWarning | kCanErrCrtlTxWarning)) != 0) {
      return ControllerState::kErrorWarning;
    }
    if ((crtl & kCanErrCrtlActive) != 0) return ControllerState::kErrorActive;
  }
  if ((cls & kCanErrCnt) != 0 && f.len >= kCanErrDlc) {
    // ISO 11898-1 fault confinement: warning limit 96, error passive at 128.
    const unsigned e = std::max(f.data[6], f.data[7]);
    if (e >= 128) return ControllerState::kErrorPassive;
    if (e >= 96) return ControllerState::kErrorWarning;
    return ControllerState::kErrorActive;
  }
  return prev;
}

CanFrame make_error_frame(std::uint32_t error_class, std::uint8_t crtl, std::uint8_t tx_errors,
                          std::uint8_t rx_errors) noexcept {
  CanFrame f;
  f.can_id = kCanErrFlag | (error_class & kCanErrMask);
  f.len = kCanErrDlc;
  f.data[1] = crtl;
  f.data[6] = tx_errors;
  f.data[7] = rx_errors;
  return f;
}

void count_error_frame(ErrorFrameCounters& c, const CanFrame& f) noexcept {
  if (!f.error()) return;
  const std::uint32_t cls = f.id();
  ++c.error_frames;
  const auto count = [cls](std::uint32_t bits, std::uint64_t& n) noexcept {
    if ((cls & bits) == 0) return false;
    ++n;
    return true;
  };
  bool known = count(kCanErrBusOff, c.bus_off);
  known = count(kCanErrRestarted, c.restarted) || known;
  known = count(kCanErrCrtl, c.controller) || known;
  known = count(kCanErrProt | kCanErrBusError, c.protocol) || known;
  known = count(kCanErrAck, c.no_ack) || known;
  known = count(kCanErrLostArb, c.lost_arbitration) || known;
  if (!known) ++c.other;
}

}  // namespace ringguard::bus
