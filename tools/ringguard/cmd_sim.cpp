// `ringguard sim`: the test cell's input streams for a named scenario (tools/sim/
// test_cell_sim.hpp) as a session log (-o, for `ringguardd --input` and `ringguard replay`),
// as a candump -L log of the DBC's input frames (--candump, for canplayer or
// `ringguard_can_tool play`) and/or live on a CAN interface in real time (--can IFACE).
//
// Exit codes: 0 written / played; 1 a file could not be written, the interface could not be
// opened or frames could not be sent; 2 bad options, configuration or scenario.
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "options.hpp"
#include "ringguard/bus/can_replay.hpp"
#include "ringguard/bus/candump_log.hpp"
#include "ringguard/bus/socketcan.hpp"
#include "test_cell_sim.hpp"

namespace ringguard::cli {

namespace {

struct SimCliOptions {
  sim::SimOptions sim;
  std::string config{RINGGUARD_DEFAULT_CONFIG};
  std::string output, candump, can, summary;
  bool list{false}, quiet{false};
};

bool write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
  f.close();
  return static_cast<bool>(f);
}

int run_sim(const SimCliOptions& o) {
  const char* me = "ringguard sim";
  if (o.list) {
    std::printf("%-14s %-9s %-9s %s\n", "scenario", "length", "event", "what happens");
    for (const sim::ScenarioInfo& s : sim::scenarios()) {
      char ev[32] = "-";
      if (s.event_s >= 0.0) std::snprintf(ev, sizeof ev, "%.1f s", s.event_s);
      std::printf("%-14s %-9s %-9s %s\n", s.name,
                  (std::to_string(static_cast<int>(s.duration_s)) + " s").c_str(), ev, s.summary);
    }
    return 0;
  }
  if (o.sim.scenario.empty()) {
    std::fprintf(stderr, "%s: --scenario is required (--list shows them)\n", me);
    return 2;
  }
  if (o.output.empty() && o.candump.empty() && o.can.empty()) {
    std::fprintf(stderr, "%s: nothing to do: give -o FILE, --candump FILE and/or --can IFACE\n",
                 me);
    return 2;
  }
  models::EngineConfig cfg;
  if (!load_config(me, o.config, cfg)) return 2;
  sim::SimOptions so = o.sim;
  if (!o.quiet) {
    so.progress = [&](const std::string& s) { std::fprintf(stderr, "%s: %s\n", me, s.c_str()); };
  }
  sim::SimSession session;
  try {
    session = sim::simulate(cfg, so);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s: %s\n", me, e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", me, e.what());
    return 1;
  }
  sim::WriteCounts counts;
  if (!o.output.empty()) {
    const std::string text = sim::session_log_text(session, &counts);
    if (!write_text(o.output, text)) {
      std::fprintf(stderr, "%s: cannot write %s\n", me, o.output.c_str());
      return 1;
    }
    if (!o.quiet) std::printf("wrote %s (%zu bytes)\n", o.output.c_str(), text.size());
  }
  std::vector<bus::LogRecord> recs;
  if (!o.candump.empty() || !o.can.empty()) {
    // A candump log's times are absolute (s since the epoch); live playing re-bases them.
    constexpr std::int64_t kLogEpoch_ns = 1'700'000'000'000'000'000;
    recs = sim::can_records(session, kLogEpoch_ns, o.can.empty() ? "can0" : o.can, &counts);
  }
  if (!o.candump.empty()) {
    std::string err;
    if (!bus::write_candump_file(o.candump, recs, err)) {
      std::fprintf(stderr, "%s: %s\n", me, err.c_str());
      return 1;
    }
    if (!o.quiet) std::printf("wrote %s (%zu frames)\n", o.candump.c_str(), recs.size());
  }
  if (!o.summary.empty() && !write_text(o.summary, sim::summary_json(session, counts))) {
    std::fprintf(stderr, "%s: cannot write %s\n", me, o.summary.c_str());
    return 1;
  }
  if (!o.quiet) {
    std::printf("scenario %s: %s, %.3g s\n", session.scenario.c_str(), session.description.c_str(),
                session.duration_s);
    for (const sim::SimEvent& e : session.events) {
      std::printf("  %8.3f s  %s\n", e.time_s, e.what.c_str());
    }
    std::printf("  expected: %s\n", session.expectation.c_str());
    if (counts.lost + counts.late + counts.duplicated > 0) {
      std::printf("  bus faults: %zu of %zu frames lost, %zu late, %zu duplicated\n", counts.lost,
                  counts.frames, counts.late, counts.duplicated);
    }
  }
  if (!o.can.empty()) {
    bus::SocketCan tx;
    bus::SocketCanOptions so_can;
    so_can.interface = o.can;
    so_can.error_mask = 0;
    if (tx.open(so_can) != bus::SocketCanError::kOk) {
      std::fprintf(stderr, "%s: cannot open CAN interface %s (errno %d)\n", me, o.can.c_str(),
                   tx.last_errno());
      return 1;
    }
    bus::MonotonicClock clock;
    bus::CanReplayer player(tx, clock);
    bus::ReplayOptions ro;
    ro.start_delay_ns = 20'000'000;
    if (!o.quiet) {
      std::fprintf(stderr, "%s: playing %zu frames on %s in real time (%.3g s)\n", me, recs.size(),
                   o.can.c_str(), session.duration_s);
    }
    const bus::ReplayResult r = player.replay(recs, ro);
    if (!o.quiet) {
      std::printf("played %zu frames on %s, %zu failed, max lateness %.3f ms\n", r.sent,
                  o.can.c_str(), r.failed, static_cast<double>(r.max_lateness_ns) * 1e-6);
    }
    if (r.failed > 0) return 1;
  }
  return 0;
}

}  // namespace

void add_sim(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<SimCliOptions>();
  CLI::App* c = app.add_subcommand(
      "sim",
      "Test-cell session simulator: the guard's input streams for a named scenario (warm-up "
      "ramp, boost, oil starvation, a sapphire hot spot seen by the IR camera through the "
      "full 3-D FE, sensor faults, bus faults) as a session log, a candump log and/or live on "
      "a CAN interface. Exit codes: 0 done; 1 a file, the interface or sending failed; 2 bad "
      "options, configuration or scenario.");
  c->add_option("-s,--scenario", o->sim.scenario, "scenario name (--list shows them)");
  c->add_flag("--list", o->list, "list the scenarios with their default length and event time");
  c->add_option("-c,--config", o->config, "engine configuration (TOML)")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  c->add_option("-o,--output", o->output,
                "write the session log here (ringguardd --input, "
                "ringguard replay -i)");
  c->add_option("--candump", o->candump, "write the CAN frames here as a candump -L log");
  c->add_option("--can", o->can, "play the CAN frames live on this interface (real time)");
  c->add_option("--summary", o->summary,
                "write the scenario, its events, the expected guard "
                "reaction and the fault counts here (JSON)");
  c->add_option("--duration", o->sim.duration_s,
                "session length (s, 0.1 … 3600; default: the "
                "scenario's)");
  c->add_option("--event", o->sim.event_s,
                "when the disturbance begins (s; default: the "
                "scenario's)");
  c->add_option("--seed", o->sim.seed, "seed of the sensor noise and the bus-fault draws")
      ->capture_default_str();
  c->add_option("--encoder-hz", o->sim.encoder_rate_hz, "encoder / TC_EngineState rate (Hz)")
      ->capture_default_str();
  c->add_option("--speed-hz", o->sim.speed_rate_hz, "speed sensor rate (Hz)")
      ->capture_default_str();
  c->add_option("--pressure-hz", o->sim.pressure_rate_hz, "cylinder pressure rate (Hz, 0: none)")
      ->capture_default_str();
  c->add_option("--film-hz", o->sim.film_rate_hz, "measured supplied film rate (Hz, 0: none)")
      ->capture_default_str();
  c->add_option("--hotspot-W-per-m2", o->sim.hotspot_W_per_m2,
                "hot spot heat flux into the bore (W/m²)")
      ->capture_default_str();
  c->add_option("--outage-s", o->sim.outage_s, "bus-lost: length of the silence (s)")
      ->capture_default_str();
  c->add_option("--reset-at", o->sim.reset_s, "send an operator reset at these times (s)");
  c->add_option("--keepalive-hz", o->sim.keepalive_hz,
                "operator keep-alive commands per second on CAN (their sequence is echoed in "
                "RG_GuardState: the input-to-guard-frame latency)")
      ->capture_default_str();
  c->add_flag("-q,--quiet", o->quiet, "print nothing but errors");
  c->callback([o, &exit_code] { exit_code = run_sim(*o); });
}

}  // namespace ringguard::cli
