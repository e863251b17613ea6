// ringguardd's run mode (issue 9): configure → restore state → activate → run, with the
// threads of ARCHITECTURE.md "The real-time loop":
//
//   main     signals (sigtimedwait: SIGTERM/SIGINT stop, SIGHUP see below), the systemd
//            notifications (READY, WATCHDOG only while the loop makes progress, STATUS,
//            STOPPING), the run duration
//   rt       prepare_rt_thread(cfg.loop), then Loop::run until stopped
//   output   drains the loop's queues every 1 ms into the session record, saves the wear
//            state every state_interval_s from the loop's wear snapshots, flushes the record
//            every second
//   input    ONE input source (one writer per mailbox channel): a session log played at its
//            own pace on the wall clock (--input), else the CAN receiver (--can,
//            can_adapter.hpp), else DDS (--dds-domain, dds_adapter.hpp); with none, every
//            required channel goes stale and the guard fails safe
//   (buses)  the output thread also sends the guard's CAN frames and DDS samples, to every
//            bus configured
//
// Stop (SIGTERM, SIGINT or the end of --duration): the input thread ends, the loop ends
// within one step, the output thread drains what is left; then the final wear state is
// saved from the stopped estimator itself (exact, not a snapshot), the record flushed and
// session.json written. Measured: well within 1 s (tests/integration/test_daemon.py).
//
// SIGHUP: the configuration file is read and checked again and the result logged — whether
// it is valid and whether it differs from the running one; nothing is applied while running
// (the artefact is bound to the configuration; limits take effect at the next start, which
// systemd's `reload` cannot do safely mid-run). The session record is flushed.
//
// Wear state at start: missing → a fresh start; sound and made for this configuration and
// grid → restored (wear maps and running hours); corrupt or made for another configuration
// → reported, set aside as *.corrupt-<UTC>, fresh start; unreadable → refused (exit 1), so a
// permission problem never silently discards the wear history.
#pragma once

#include <cstdint>
#include <string>

namespace ringguard::daemon {

struct DaemonOptions {
  std::string config_path;  ///< empty: the embedded optical-engine configuration
  std::string artefact_path;
  std::string state_path;  ///< empty: no persistent state
  double state_interval_s{60.0};
  std::string record_root;     ///< empty: no session record; else a folder per run in it
  std::string input_log;       ///< empty: no input source (the channels go stale → fail-safe)
  std::string can_interface;   ///< empty: no CAN; else inputs from and outputs to it (SocketCAN)
  int dds_domain{-1};          ///< < 0: no DDS; else the domain id (0 … 230)
  std::uint32_t engine_id{1};  ///< the DDS engine key (≥ 1)
  std::string dds_config;      ///< Cyclone XML or file:// URI; empty: the loopback default
  std::string dds_partition{"ringguard"};  ///< DDS partition (tests: one of their own)
  double duration_s{0.0};                  ///< > 0: stop after this long
  bool quiet{false};
};

/// Runs the daemon; returns the process exit code (0 clean stop, 1 refused or failed at
/// run time, 2 configuration error).
int run_daemon(const DaemonOptions& o);

}  // namespace ringguard::daemon
