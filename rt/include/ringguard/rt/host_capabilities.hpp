// What this host lets the real-time loop do: SCHED_FIFO, mlockall, CPU affinity.
//
// The loop asks for all three at activate; where one is refused it runs without it and
// says so (a warning, not a failure). This probe tells the operator beforehand, without
// changing the calling process: it checks limits and permissions, it does not switch
// scheduling policy or lock memory. Not for the RT path (it makes system calls).
#pragma once

#include <cstdint>

namespace ringguard::rt {

struct HostCapabilities {
  int cpu_count{0};          ///< CPUs this process may run on (sched_getaffinity)
  int fifo_priority_min{0};  ///< SCHED_FIFO priority range of the kernel
  int fifo_priority_max{0};
  bool fifo_permitted{false};     ///< may raise to SCHED_FIFO (root, CAP_SYS_NICE or RLIMIT_RTPRIO)
  std::int64_t rtprio_limit{0};   ///< RLIMIT_RTPRIO soft limit (−1 = unlimited)
  bool memlock_unlimited{false};  ///< RLIMIT_MEMLOCK is unlimited or the process is privileged
  std::int64_t memlock_limit_bytes{0};  ///< RLIMIT_MEMLOCK soft limit (−1 = unlimited)
  bool privileged{false};               ///< effective uid 0
};

/// Reads the host's limits; never throws, never changes the process.
[[nodiscard]] HostCapabilities probe_host_capabilities() noexcept;

}  // namespace ringguard::rt
