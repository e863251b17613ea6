// ringguardd — the real-time guard daemon (links rt + bus + models + the TOML reader, never
// offline). Run mode: daemon.hpp. --check-host reports what the host allows the RT loop.
#include <cstdio>
#include <cstdlib>
#include <string>

#include <CLI/CLI.hpp>

#include "daemon.hpp"
#include "embedded_config.hpp"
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
  CLI::App app{
      "ringguardd — real-time oil-film, wear and sapphire-risk guard daemon.\n"
      "Runs the fixed-step loop on the artefact until SIGTERM/SIGINT (or --duration), "
      "saves the wear state and writes a session record. SIGHUP re-checks the configuration "
      "file and reports; nothing is applied while running.\n"
      "Inputs come from one source: --input, else --can, else --dds-domain; outputs go to "
      "every bus given.\n"
      "Exit codes: 0 clean stop; 1 refused or failed at run time (artefact, state, record); "
      "2 bad options, configuration or input log."};
  app.set_version_flag("--version", std::string("ringguardd ") + ringguard::kVersion);
  ringguard::daemon::DaemonOptions o;
  const char* env_artefact = std::getenv("RINGGUARD_ARTEFACT");
  o.artefact_path = env_artefact != nullptr ? env_artefact : "/var/lib/ringguard/optical_engine.h5";
  o.state_path = "/var/lib/ringguard/wear_state.bin";
  o.record_root = "/var/lib/ringguard/sessions";
  bool host = false, print_config = false, no_state = false, no_record = false;
  app.add_flag("--check-host", host,
               "report what this host permits the real-time loop (SCHED_FIFO, mlockall, CPUs)");
  app.add_flag("--print-default-config", print_config,
               "print the embedded optical-engine configuration (TOML) and exit");
  app.add_option("-c,--config", o.config_path,
                 "engine configuration (TOML); default: the embedded optical engine "
                 "(--print-default-config shows it)");
  app.add_option("-a,--artefact", o.artefact_path,
                 "artefact made from this configuration by `ringguard tables` (default "
                 "$RINGGUARD_ARTEFACT, else /var/lib/ringguard/optical_engine.h5)");
  app.add_option("--state", o.state_path,
                 "wear state file: restored at start, saved every --state-interval and at stop")
      ->capture_default_str();
  app.add_flag("--no-state", no_state, "keep no wear state (tests)");
  app.add_option("--state-interval", o.state_interval_s, "seconds between wear-state saves")
      ->check(CLI::Range(0.1, 86400.0))
      ->capture_default_str();
  app.add_option("--record", o.record_root,
                 "folder for session records (one sub-folder per run, named by its UTC start)")
      ->capture_default_str();
  app.add_flag("--no-record", no_record, "write no session record");
  app.add_option("-i,--input", o.input_log,
                 "input source: a session log (rt/session_log.hpp) played on the wall clock");
  app.add_option("--can", o.can_interface,
                 "SocketCAN interface (e.g. can0, vcan0): test-cell inputs from it, the guard's "
                 "frames (bus/dbc/ringguard.dbc) to it");
  app.add_option("--dds-domain", o.dds_domain,
                 "DDS domain id (0 … 230): the guard's topics (bus/README-dds.md) published, "
                 "engine state and commands read; default: no DDS")
      ->check(CLI::Range(0, 230));
  app.add_option("--engine-id", o.engine_id, "the engine's DDS key (≥ 1)")
      ->check(CLI::Range(1U, 0xFFFFFFFFU))
      ->capture_default_str();
  app.add_option("--dds-config", o.dds_config,
                 "Cyclone DDS configuration (XML text or file://path); default: the shipped "
                 "loopback-only configuration (bus/config/cyclonedds-loopback.xml)");
  app.add_option("--dds-partition", o.dds_partition, "DDS partition of every entity")
      ->capture_default_str();
  app.add_option("--duration", o.duration_s, "stop after this many seconds (0: run until a signal)")
      ->check(CLI::Range(0.0, 1e9));
  app.add_flag("-q,--quiet", o.quiet, "print only warnings and errors");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (host) return check_host();
  if (print_config) {
    std::fputs(ringguard::daemon::kEmbeddedConfigToml, stdout);
    return 0;
  }
  if (no_state) o.state_path.clear();
  if (no_record) o.record_root.clear();
  return ringguard::daemon::run_daemon(o);
}
