#include "ringguard/rt/host_capabilities.hpp"

#include <sched.h>
#include <sys/resource.h>
#include <unistd.h>

namespace ringguard::rt {

namespace {
std::int64_t as_limit(rlim_t v) noexcept {
  return v == RLIM_INFINITY ? -1 : static_cast<std::int64_t>(v);
}
}  // namespace

HostCapabilities probe_host_capabilities() noexcept {
  HostCapabilities c;
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0) c.cpu_count = CPU_COUNT(&set);
  c.fifo_priority_min = sched_get_priority_min(SCHED_FIFO);
  c.fifo_priority_max = sched_get_priority_max(SCHED_FIFO);
  c.privileged = geteuid() == 0;

  rlimit lim{};
  if (getrlimit(RLIMIT_RTPRIO, &lim) == 0) c.rtprio_limit = as_limit(lim.rlim_cur);
  // Root normally passes the capability check; an unprivileged process needs a non-zero
  // RLIMIT_RTPRIO. (CAP_SYS_NICE without root is not visible without libcap; such a daemon
  // reports "not permitted" here and the loop's own attempt at activate decides.)
  c.fifo_permitted = c.privileged || c.rtprio_limit != 0;
  if (getrlimit(RLIMIT_MEMLOCK, &lim) == 0) c.memlock_limit_bytes = as_limit(lim.rlim_cur);
  c.memlock_unlimited = c.privileged || c.memlock_limit_bytes == -1;
  return c;
}

}  // namespace ringguard::rt
