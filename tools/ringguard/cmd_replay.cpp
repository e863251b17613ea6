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
};

std::string g9(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

bool write_csv(const std::string& dir, const Columns& c, std::string& err) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    err = "cannot create " + dir + ": " + ec.message();
    return false;
  }
  const auto open = [&](const char* name) -> std::FILE* {
    std::FILE* f = std::fopen((fs::path(dir) / name).c_str(), "w");
    if (f == nullptr) err = "cannot write " + (fs::path(dir) / name).string();
    return f;
  };
  std::FILE* t = open("telemetry.csv");
  if (t == nullptr) return false;
  std::fprintf(t,
               "step,time_s,crank_deg,speed_rpm,tracker,estimate,pressure_source,"
               "cylinder_pressure_Pa,film_ratio_min,film_ratio_node,asperity_share,"
               "friction_power_W,wear_rate_max_m_per_s,bore_wear_max_m,surface_temperature_max_K,"
               "through_wall_delta_K,stress_ratio,heating_rate_K_per_s,risk_index,guard_level\n");
  for (std::size_t k = 0; k < c.t_time.size(); ++k) {
    std::fprintf(t, "%d,%s,%s,%s,%s,%s,%s,%s,%s,%d,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s\n", c.t_step[k],
                 g9(c.t_time[k]).c_str(), g9(c.t_crank[k]).c_str(), g9(c.t_speed[k]).c_str(),
                 rt::tracker_status_name(static_cast<rt::TrackerStatus>(c.t_tracker[k])),
                 rt::estimate_status_name(static_cast<rt::EstimateStatus>(c.t_estimate[k])),
                 rt::pressure_source_name(static_cast<rt::PressureSource>(c.t_source[k])),
                 g9(c.t_p[k]).c_str(), g9(c.t_ratio[k]).c_str(), c.t_ratio_node[k],
                 g9(c.t_share[k]).c_str(), g9(c.t_power[k]).c_str(), g9(c.t_wear[k]).c_str(),
                 g9(c.t_bore_wear[k]).c_str(), g9(c.t_ts[k]).c_str(), g9(c.t_dt[k]).c_str(),
                 g9(c.t_stress[k]).c_str(), g9(c.t_rate[k]).c_str(), g9(c.t_risk[k]).c_str(),
                 rt::guard_level_name(static_cast<rt::GuardLevel>(c.t_level[k])));
  }
  std::fclose(t);
  std::FILE* e = open("events.csv");
  if (e == nullptr) return false;
  std::fprintf(e, "sequence,time_s,crank_deg,quantity,from,to,reason,detail,value,threshold\n");
  for (const rt::GuardEvent& x : c.events) {
    std::fprintf(e, "%u,%s,%s,%s,%s,%s,%s,%u,%s,%s\n", x.sequence, g9(x.time_ns * 1e-9).c_str(),
                 g9(x.crank_deg).c_str(), rt::quantity_name(x.quantity),
                 rt::guard_level_name(x.from), rt::guard_level_name(x.to),
                 rt::guard_reason_name(x.reason), static_cast<unsigned>(x.detail),
                 g9(x.value).c_str(), g9(x.threshold).c_str());
  }
  std::fclose(e);
  std::FILE* s = open("status.csv");
  if (s == nullptr) return false;
  std::fprintf(s, "step,time_s,overall,changed");
  for (std::size_t q = 0; q < rt::kQuantityCount; ++q) std::fprintf(s, ",%s", rt::quantity_name(q));
  std::fprintf(s, "\n");
  for (std::size_t k = 0; k < c.s_time.size(); ++k) {
    std::fprintf(s, "%d,%s,%s,%d", c.s_step[k], g9(c.s_time[k]).c_str(),
                 rt::guard_level_name(static_cast<rt::GuardLevel>(c.s_overall[k])),
                 static_cast<int>(c.s_changed[k]));
    for (std::size_t q = 0; q < rt::kQuantityCount; ++q) {
      const std::size_t i = k * rt::kQuantityCount + q;
      std::fprintf(s, ",%s%s", rt::guard_level_name(static_cast<rt::GuardLevel>(c.s_level[i])),
                   c.s_latched[i] != 0 ? "*" : "");
    }
    std::fprintf(s, "\n");
  }
  std::fclose(s);
  return true;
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
  sinks.telemetry = [&c](const rt::Telemetry& r) {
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
  sinks.status = [&c](const rt::GuardStatus& s) {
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
  sinks.event = [&c](const rt::GuardEvent& e) { c.events.push_back(e); };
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
