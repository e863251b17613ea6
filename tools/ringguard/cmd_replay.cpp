// `ringguard replay`: runs the real-time loop (rt/loop.hpp) step-locked on the recorded inputs
// of a session log (rt/session_log.hpp) as fast as it can, and writes every output record
// and guard event: HDF5 (-o) and, with --csv DIR, the CSV files the change-indication test
// compares (tests/data/change_indication/). Two runs give identical outputs.
//
// Exit codes: 0 replayed; 1 the session log, the artefact or the loop refused (message on
// stderr); 2 bad options or configuration.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "config/engine_config_toml.hpp"
#include "options.hpp"
#include "progress.hpp"
#include "ringguard/offline/h5_writer.hpp"
#include "ringguard/rt/loop.hpp"
#include "ringguard/rt/record_csv.hpp"
#include "ringguard/rt/session_log.hpp"

namespace ringguard::cli {

namespace {

struct ReplayOptions {
  std::string input;
  std::string artefact;
  std::string config{RINGGUARD_DEFAULT_CONFIG};
  std::string output;
  std::string csv_dir;
  double duration_s{0.0};
  bool quiet{false};
};

// Columns of the records, appended as they come.
struct Columns {
  int nodes{0};
  std::vector<double> t_time, t_crank, t_speed, t_p, t_h, t_ratio, t_share, t_power, t_wear,
      t_bore_wear, t_ts, t_dt, t_stress, t_rate, t_risk;
  std::vector<std::int32_t> t_step, t_ratio_node, t_wear_node, t_risk_node;
  std::vector<std::uint8_t> t_tracker, t_estimate, t_source, t_regime, t_level, t_criterion,
      t_thermal;
  std::vector<double> s_time;
  std::vector<std::int32_t> s_step;
  std::vector<std::uint8_t> s_overall, s_level, s_latched, s_changed;
  std::vector<rt::GuardEvent> events;
  std::vector<rt::HealthRecord> health;
  std::string csv_telemetry, csv_status, csv_events;  // with --csv only
};

// The CSV files of --csv (rt/record_csv.hpp: the change-indication goldens' format).
bool write_csv(const std::string& dir, const Columns& c, std::string& err) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    err = "cannot create " + dir + ": " + ec.message();
    return false;
  }
  const auto put = [&](const char* name, const std::string& header, const std::string& body) {
    std::FILE* f = std::fopen((fs::path(dir) / name).c_str(), "w");
    if (f == nullptr) {
      err = "cannot write " + (fs::path(dir) / name).string();
      return false;
    }
    const bool ok = std::fwrite(header.data(), 1, header.size(), f) == header.size() &&
                    std::fwrite(body.data(), 1, body.size(), f) == body.size();
    if (std::fclose(f) != 0 || !ok) {
      err = "writing " + (fs::path(dir) / name).string() + " failed";
      return false;
    }
    return true;
  };
  return put("telemetry.csv", rt::telemetry_csv_header(), c.csv_telemetry) &&
         put("events.csv", rt::events_csv_header(), c.csv_events) &&
         put("status.csv", rt::status_csv_header(), c.csv_status);
}

void write_h5(const ReplayOptions& o, const std::string& hash, const Columns& c,
              std::uint64_t steps) {
  offline::H5Writer w(o.output);
  w.attribute("/", "session", o.input);
  w.attribute("/", "artefact", o.artefact);
  w.attribute("/", "config_hash", hash);
  w.attribute("/", "steps", static_cast<double>(steps));
  const auto n = static_cast<std::uint64_t>(c.t_time.size());
  const auto nodes = static_cast<std::uint64_t>(c.nodes);
  w.group("/telemetry");
  w.dataset("/telemetry/step", c.t_step, {n}, "1");
  w.dataset("/telemetry/time_s", c.t_time, {n}, "s");
  w.dataset("/telemetry/crank_deg", c.t_crank, {n}, "deg");
  w.dataset("/telemetry/speed_rpm", c.t_speed, {n}, "rpm");
  w.dataset("/telemetry/tracker", c.t_tracker, {n}, "1");
  w.dataset("/telemetry/estimate", c.t_estimate, {n}, "1");
  w.dataset("/telemetry/pressure_source", c.t_source, {n}, "1");
  w.dataset("/telemetry/cylinder_pressure_Pa", c.t_p, {n}, "Pa");
  w.dataset("/telemetry/h_min_m", c.t_h, {n, nodes}, "m");
  w.dataset("/telemetry/regime", c.t_regime, {n, nodes}, "1");
  w.dataset("/telemetry/film_ratio_min", c.t_ratio, {n}, "1");
  w.dataset("/telemetry/film_ratio_node", c.t_ratio_node, {n}, "1");
  w.dataset("/telemetry/asperity_share", c.t_share, {n}, "1");
  w.dataset("/telemetry/friction_power_W", c.t_power, {n}, "W");
  w.dataset("/telemetry/wear_rate_max_m_per_s", c.t_wear, {n}, "m/s");
  w.dataset("/telemetry/wear_rate_node", c.t_wear_node, {n}, "1");
  w.dataset("/telemetry/bore_wear_max_m", c.t_bore_wear, {n}, "m");
  w.dataset("/telemetry/surface_temperature_max_K", c.t_ts, {n}, "K");
  w.dataset("/telemetry/through_wall_delta_K", c.t_dt, {n}, "K");
  w.dataset("/telemetry/stress_ratio", c.t_stress, {n}, "1");
  w.dataset("/telemetry/heating_rate_K_per_s", c.t_rate, {n}, "K/s");
  w.dataset("/telemetry/risk_index", c.t_risk, {n}, "1");
  w.dataset("/telemetry/risk_criterion", c.t_criterion, {n}, "1");
  w.dataset("/telemetry/risk_fe_node", c.t_risk_node, {n}, "1");
  w.dataset("/telemetry/thermal_status", c.t_thermal, {n}, "1");
  w.dataset("/telemetry/guard_level", c.t_level, {n}, "1");
  const auto ns = static_cast<std::uint64_t>(c.s_time.size());
  const auto q = static_cast<std::uint64_t>(rt::kQuantityCount);
  std::string names;
  for (std::size_t k = 0; k < rt::kQuantityCount; ++k) {
    names += (k > 0 ? "," : "") + std::string(rt::quantity_name(k));
  }
  w.group("/guard_status");
  w.attribute("/guard_status", "quantities", names);
  w.attribute("/guard_status", "levels", "0 ok, 1 warn, 2 alarm, 3 shutdown");
  w.dataset("/guard_status/step", c.s_step, {ns}, "1");
  w.dataset("/guard_status/time_s", c.s_time, {ns}, "s");
  w.dataset("/guard_status/overall", c.s_overall, {ns}, "1");
  w.dataset("/guard_status/level", c.s_level, {ns, q}, "1");
  w.dataset("/guard_status/latched", c.s_latched, {ns, q}, "1");
  w.dataset("/guard_status/changed", c.s_changed, {ns}, "1");
  const auto ne = static_cast<std::uint64_t>(c.events.size());
  std::vector<double> et, ec, ev, eth;
  std::vector<std::int32_t> eseq, eq;
  std::vector<std::uint8_t> efrom, eto, ereason, edetail;
  for (const auto& e : c.events) {
    et.push_back(static_cast<double>(e.time_ns) * 1e-9);
    ec.push_back(e.crank_deg);
    ev.push_back(e.value);
    eth.push_back(e.threshold);
    eseq.push_back(static_cast<std::int32_t>(e.sequence));
    eq.push_back(e.quantity);
    efrom.push_back(static_cast<std::uint8_t>(e.from));
    eto.push_back(static_cast<std::uint8_t>(e.to));
    ereason.push_back(static_cast<std::uint8_t>(e.reason));
    edetail.push_back(e.detail);
  }
  w.group("/events");
  w.attribute("/events", "quantities", names);
  w.dataset("/events/sequence", eseq, {ne}, "1");
  w.dataset("/events/time_s", et, {ne}, "s");
  w.dataset("/events/crank_deg", ec, {ne}, "deg");
  w.dataset("/events/quantity", eq, {ne}, "1");
  w.dataset("/events/from", efrom, {ne}, "1");
  w.dataset("/events/to", eto, {ne}, "1");
  w.dataset("/events/reason", ereason, {ne}, "1");
  w.dataset("/events/detail", edetail, {ne}, "1");
  w.dataset("/events/value", ev, {ne}, "1");
  w.dataset("/events/threshold", eth, {ne}, "1");
  const auto nh = static_cast<std::uint64_t>(c.health.size());
  std::vector<double> ht;
  std::vector<std::int32_t> hover, hskip, hdrop;
  for (const auto& h : c.health) {
    ht.push_back(static_cast<double>(h.time_ns) * 1e-9);
    hover.push_back(static_cast<std::int32_t>(h.loop.overruns));
    hskip.push_back(static_cast<std::int32_t>(h.loop.skipped_periods));
    hdrop.push_back(static_cast<std::int32_t>(h.telemetry_dropped + h.status_dropped +
                                              h.health_dropped + h.events_dropped));
  }
  w.group("/health");
  w.dataset("/health/time_s", ht, {nh}, "s");
  w.dataset("/health/overruns", hover, {nh}, "1");
  w.dataset("/health/skipped_periods", hskip, {nh}, "1");
  w.dataset("/health/records_dropped", hdrop, {nh}, "1");
  w.close();
}

int run_replay(const ReplayOptions& o) {
  const char* me = "ringguard replay";
  models::EngineConfig cfg;
  if (!load_config(me, o.config, cfg)) return 2;
  const std::string hash = config::config_hash(cfg);
  const rt::SessionLogResult log = rt::read_session_log(o.input);
  if (!log.ok) {
    std::fprintf(stderr, "%s: %s\n", me, log.error.c_str());
    return 1;
  }
  rt::SimulatedClock clock;
  rt::Loop loop(clock);
  if (!loop.configure(cfg, hash, o.artefact)) {
    std::fprintf(stderr, "%s: %s\n", me, loop.error().c_str());
    return 1;
  }
  Columns c;
  c.nodes = static_cast<int>(loop.estimator().ring().h_min_m().size());
  rt::ReplaySinks sinks;
  const bool csv = !o.csv_dir.empty();
  sinks.telemetry = [&c, csv](const rt::Telemetry& r) {
    if (csv) rt::append_telemetry_csv(c.csv_telemetry, r);
    c.t_step.push_back(static_cast<std::int32_t>(r.step));
    c.t_time.push_back(static_cast<double>(r.time_ns) * 1e-9);
    c.t_crank.push_back(r.crank_deg);
    c.t_speed.push_back(r.speed_rpm);
    c.t_tracker.push_back(static_cast<std::uint8_t>(r.tracker));
    c.t_estimate.push_back(static_cast<std::uint8_t>(r.estimate));
    c.t_source.push_back(static_cast<std::uint8_t>(r.pressure_source));
    c.t_p.push_back(r.cylinder_pressure_Pa);
    for (int i = 0; i < c.nodes; ++i) {
      c.t_h.push_back(r.h_min_m[static_cast<std::size_t>(i)]);
      c.t_regime.push_back(r.regime[static_cast<std::size_t>(i)]);
    }
    c.t_ratio.push_back(r.film_ratio_min);
    c.t_ratio_node.push_back(r.film_ratio_node);
    c.t_share.push_back(r.asperity_share);
    c.t_power.push_back(r.friction_power_W);
    c.t_wear.push_back(r.wear_rate_max_m_per_s);
    c.t_wear_node.push_back(r.wear_rate_node);
    c.t_bore_wear.push_back(r.bore_wear_max_m);
    c.t_ts.push_back(r.surface_temperature_max_K);
    c.t_dt.push_back(r.through_wall_delta_K);
    c.t_stress.push_back(r.stress_ratio);
    c.t_rate.push_back(r.heating_rate_K_per_s);
    c.t_risk.push_back(r.risk_index);
    c.t_criterion.push_back(r.risk_criterion);
    c.t_risk_node.push_back(r.risk_node);
    c.t_thermal.push_back(static_cast<std::uint8_t>(r.thermal));
    c.t_level.push_back(static_cast<std::uint8_t>(r.guard_level));
  };
  sinks.status = [&c, csv](const rt::GuardStatus& s) {
    if (csv) rt::append_status_csv(c.csv_status, s);
    c.s_step.push_back(static_cast<std::int32_t>(s.step));
    c.s_time.push_back(static_cast<double>(s.time_ns) * 1e-9);
    c.s_overall.push_back(static_cast<std::uint8_t>(s.overall));
    for (std::size_t q = 0; q < rt::kQuantityCount; ++q) {
      c.s_level.push_back(static_cast<std::uint8_t>(s.level[q]));
      c.s_latched.push_back(s.latched[q] ? 1 : 0);
    }
    c.s_changed.push_back(s.changed ? 1 : 0);
  };
  sinks.health = [&c](const rt::HealthRecord& h) { c.health.push_back(h); };
  sinks.event = [&c, csv](const rt::GuardEvent& e) {
    if (csv) rt::append_event_csv(c.csv_events, e);
    c.events.push_back(e);
  };
  Progress bar(!o.quiet, "replay");
  sinks.progress = [&bar](std::uint64_t done, std::uint64_t total) {
    bar(static_cast<std::size_t>(done), static_cast<std::size_t>(std::max(done, total)));
  };
  const auto t0 = std::chrono::steady_clock::now();
  const rt::ReplayResult r = rt::replay_session(loop, clock, log.log, o.duration_s, sinks);
  bar(static_cast<std::size_t>(r.steps), static_cast<std::size_t>(r.steps));
  if (!r.ok) {
    std::fprintf(stderr, "%s: %s\n", me, r.error.c_str());
    return 1;
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  try {
    write_h5(o, hash, c, r.steps);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: writing %s: %s\n", me, o.output.c_str(), e.what());
    return 1;
  }
  if (!o.csv_dir.empty()) {
    std::string err;
    if (!write_csv(o.csv_dir, c, err)) {
      std::fprintf(stderr, "%s: %s\n", me, err.c_str());
      return 1;
    }
  }
  const double sim_s = static_cast<double>(r.steps) * static_cast<double>(loop.period_ns()) * 1e-9;
  const std::uint8_t worst =
      c.s_overall.empty() ? 0 : *std::max_element(c.s_overall.begin(), c.s_overall.end());
  std::printf(
      "replayed %s: %llu samples, %llu steps of %.0f us = %.3f s of session in %.2f s "
      "(%.0fx real time)\n",
      o.input.c_str(), static_cast<unsigned long long>(r.samples_published),
      static_cast<unsigned long long>(r.steps), loop.period_ns() * 1e-3, sim_s, wall_s,
      wall_s > 0 ? sim_s / wall_s : 0.0);
  std::printf(
      "  %zu telemetry records, %zu guard status records, %zu guard events; worst level "
      "%s; final level %s\n",
      c.t_time.size(), c.s_time.size(), c.events.size(),
      rt::guard_level_name(static_cast<rt::GuardLevel>(worst)),
      c.s_overall.empty() ? "-"
                          : rt::guard_level_name(static_cast<rt::GuardLevel>(c.s_overall.back())));
  std::printf("  written %s%s%s\n", o.output.c_str(), o.csv_dir.empty() ? "" : " and CSV in ",
              o.csv_dir.c_str());
  return 0;
}

}  // namespace

void add_replay(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<ReplayOptions>();
  CLI::App* sub = app.add_subcommand(
      "replay",
      "Run the real-time loop step-locked on a recorded session (inputs as logged, simulated "
      "time, as fast as possible) and write every output record and guard event. Two runs give "
      "identical outputs. The session log format is in rt/include/ringguard/rt/session_log.hpp.\n"
      "Exit codes: 0 replayed, 1 session log, artefact or loop refused, 2 bad options or "
      "configuration.");
  sub->add_option("-i,--input", opts->input, "session log (ringguard-session 1 text)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("-a,--artefact", opts->artefact,
                  "artefact made for the configuration "
                  "(ringguard tables)")
      ->required();
  sub->add_option("-c,--config", opts->config,
                  "engine configuration (TOML); its hash must be the artefact's")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--output", opts->output,
                  "HDF5 output: /telemetry, /guard_status, /events, /health")
      ->required();
  sub->add_option("--csv", opts->csv_dir,
                  "also write telemetry.csv, status.csv and events.csv (9 significant digits) "
                  "into this directory");
  sub->add_option("--duration", opts->duration_s,
                  "seconds of session to run (default: until the last sample + one step)")
      ->check(CLI::Range(0.0, 1e7));
  sub->add_flag("-q,--quiet", opts->quiet, "no progress bar");
  sub->callback([opts, &exit_code] { exit_code = run_replay(*opts); });
}

}  // namespace ringguard::cli
