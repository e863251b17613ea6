// ringguardd — the real-time guard daemon (links rt + bus + models, never offline).
//
// This build can report what the host allows the real-time loop (--check-host); the loop
// itself is built in rt/ by issue 7 and the daemon's run mode by issue 9.
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "ringguard/rt/host_capabilities.hpp"
#include "ringguard/version.hpp"

namespace {
int check_host() {
  const auto c = ringguard::rt::probe_host_capabilities();
  std::printf("cpus available:        %d\n", c.cpu_count);
  std::printf("SCHED_FIFO priorities: %d–%d, %s (RLIMIT_RTPRIO %lld%s)\n", c.fifo_priority_min,
              c.fifo_priority_max, c.fifo_permitted ? "permitted" : "NOT permitted",
              static_cast<long long>(c.rtprio_limit), c.privileged ? ", running as root" : "");
  if (c.memlock_limit_bytes < 0) {
    std::printf("mlockall:              %s (RLIMIT_MEMLOCK unlimited)\n",
                c.memlock_unlimited ? "permitted" : "limited");
  } else {
    std::printf("mlockall:              %s (RLIMIT_MEMLOCK %lld bytes)\n",
                c.memlock_unlimited ? "permitted" : "limited",
                static_cast<long long>(c.memlock_limit_bytes));
  }
  if (!c.fifo_permitted || !c.memlock_unlimited) {
    std::printf(
        "note: grant CAP_SYS_NICE and CAP_IPC_LOCK (or raise RLIMIT_RTPRIO and "
        "RLIMIT_MEMLOCK) for real-time operation; without them the loop runs with a "
        "warning.\n");
  }
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ringguardd — real-time oil-film, wear and sapphire-risk guard daemon"};
  app.set_version_flag("--version", std::string("ringguardd ") + ringguard::kVersion);
  bool host = false;
  app.add_flag("--check-host", host,
               "report what this host permits the real-time loop (SCHED_FIFO, mlockall, CPUs)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (host) return check_host();
  std::fprintf(stderr,
               "ringguardd: this build has no run mode yet (the real-time loop is issue 7); "
               "use --check-host or --help\n");
  return 2;
}
