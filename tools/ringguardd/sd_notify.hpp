// The systemd notification protocol (sd_notify(3)), spoken directly: one datagram per message
// on the AF_UNIX socket named by $NOTIFY_SOCKET (a path, or "@name" for the abstract
// namespace). Without $NOTIFY_SOCKET (not started by systemd with Type=notify) every call is
// a no-op. The watchdog interval comes from $WATCHDOG_USEC (honoured only when $WATCHDOG_PID
// is unset or ours), as sd_watchdog_enabled(3) reads it.
//
// Non-RT code: called from the daemon's main thread only.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace ringguard::daemon {

class SdNotifier {
 public:
  /// Reads the environment; opens the socket when $NOTIFY_SOCKET is set.
  SdNotifier();
  ~SdNotifier();
  SdNotifier(const SdNotifier&) = delete;
  SdNotifier& operator=(const SdNotifier&) = delete;

  [[nodiscard]] bool enabled() const noexcept { return fd_ >= 0; }
  /// The watchdog interval systemd expects pings within (µs), 0 when none is set.
  [[nodiscard]] std::uint64_t watchdog_usec() const noexcept { return watchdog_usec_; }
  /// Sends `state` ("READY=1", "WATCHDOG=1", "STATUS=…", "STOPPING=1", lines joined by \n).
  /// False when enabled and the send failed (the reason in last_error()).
  bool notify(std::string_view state) noexcept;
  [[nodiscard]] const std::string& last_error() const noexcept { return error_; }

 private:
  int fd_{-1};
  std::string address_;  // sun_path bytes (a leading 0 for the abstract namespace)
  std::uint64_t watchdog_usec_{0};
  std::string error_;
};

}  // namespace ringguard::daemon
