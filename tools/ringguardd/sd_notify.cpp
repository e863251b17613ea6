#include "sd_notify.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <cstring>

namespace ringguard::daemon {

SdNotifier::SdNotifier() {
  const char* sock = std::getenv("NOTIFY_SOCKET");
  if (sock != nullptr && sock[0] != '\0') {
    address_ = sock;
    if (address_[0] == '@') address_[0] = '\0';  // abstract namespace
    if (address_.size() < sizeof(sockaddr_un::sun_path)) {
      fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    } else {
      error_ = "NOTIFY_SOCKET is longer than a socket path";
    }
  }
  const char* usec = std::getenv("WATCHDOG_USEC");
  const char* pid = std::getenv("WATCHDOG_PID");
  const bool ours = pid == nullptr || std::strtoll(pid, nullptr, 10) == ::getpid();
  if (usec != nullptr && ours) watchdog_usec_ = std::strtoull(usec, nullptr, 10);
}

SdNotifier::~SdNotifier() {
  if (fd_ >= 0) ::close(fd_);
}

bool SdNotifier::notify(std::string_view state) noexcept {
  if (fd_ < 0) return true;
  sockaddr_un sa{};
  sa.sun_family = AF_UNIX;
  std::memcpy(sa.sun_path, address_.data(), address_.size());
  const auto len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + address_.size() +
                                          (address_[0] == '\0' ? 0 : 1));
  const ssize_t n = ::sendto(fd_, state.data(), state.size(), MSG_NOSIGNAL,
                             reinterpret_cast<const sockaddr*>(&sa), len);
  if (n < 0) {
    error_ = std::string("sd_notify: ") + std::strerror(errno);
    return false;
  }
  return true;
}

}  // namespace ringguard::daemon
