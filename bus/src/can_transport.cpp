#include "ringguard/bus/can_transport.hpp"

namespace ringguard::bus {

const char* tx_status_name(TxStatus s) noexcept {
  switch (s) {
    case TxStatus::kOk:
      return "ok";
    case TxStatus::kNoBuffers:
      return "no_buffers";
    case TxStatus::kWouldBlock:
      return "would_block";
    case TxStatus::kNotSupported:
      return "not_supported";
    case TxStatus::kDown:
      return "down";
    case TxStatus::kError:
      return "error";
  }
  return "unknown";
}

}  // namespace ringguard::bus
