// `ringguard validate`: the reduced ring estimator against the full 3-D cycle solve at
// held-out operating points (offline/include/ringguard/offline/estimator_validation.hpp), and
// optionally the sapphire reduced model against the full FE (sapphire_model.hpp), printed
// per quantity with median / p95 / max and the dead centres apart, against the issue-6
// targets. Exit codes: 0 every target met; 1 the comparison ran and a target was missed;
// 2 bad configuration or options; 4 a solve failed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "config/engine_config_toml.hpp"
#include "options.hpp"
#include "progress.hpp"
#include "ringguard/offline/cycle.hpp"
#include "ringguard/offline/estimator_validation.hpp"
#include "ringguard/offline/ring_tables.hpp"
#include "ringguard/offline/sapphire_model.hpp"
#include "ringguard/offline/thermal_loads.hpp"
#include "table_grid.hpp"

namespace ringguard::cli {

namespace {

// The issue-6 accuracy targets (relative errors).
constexpr double kFilmMedianTarget = 0.02;
constexpr double kFilmP95Target = 0.05;
constexpr double kFrictionTarget = 0.03;
constexpr double kWearTarget = 0.05;
constexpr double kPeakRiseTarget = 0.02;

struct ValidateOptions {
  std::string config;
  std::string points{"standard"};
  std::vector<int> only;
  int substeps{1};
  double dead_centre_window_deg{10.0};
  int threads{0};
  std::string table_grid;
  bool thermal{false};
  double thermal_duration_s{60.0};
  double friction_scale{1.0};
  bool json{false};
  bool quiet{false};
};

models::HotSpot hot_spot(double angle_rad, double axial_m, double amplitude_K) {
  models::HotSpot s;
  s.angle_rad = angle_rad;
  s.axial_m = axial_m;
  s.amplitude_K = amplitude_K;
  s.width_angle_rad = 0.5;
  s.width_axial_m = 0.015;
  return s;
}

// Held-out points around the configured operating point: none of these speeds, pressures,
// temperatures or supplies is a table node (the tables are dimensionless — ring_tables.hpp —
// so every physical point is off the grid), and together they cover the optical engine's
// envelope: warm-up speeds, 2 and 8 PSI boost, a hot spot, starved and well supplied bores.
std::vector<offline::HeldOutPoint> held_out_points(const std::string& set) {
  std::vector<offline::HeldOutPoint> p;
  auto add = [&](const char* label, double rpm, double p_Pa, double shift_K, double supply_m) {
    offline::HeldOutPoint h;
    h.label = label;
    h.speed_rpm = rpm;
    h.intake_pressure_Pa = p_Pa;
    h.bore_temperature_shift_K = shift_K;
    h.supply_constant_m = supply_m;
    p.push_back(h);
  };
  add("1230 rpm, 97 kPa, +7 K, hot spot 35 K, bore-state supply", 1230.0, 97e3, 7.0, 0.0);
  p.back().hot_spots.push_back(hot_spot(1.1, 0.02, 35.0));
  add("1730 rpm, 131 kPa, -4 K, constant supply 1.3 um", 1730.0, 131e3, -4.0, 1.3e-6);
  if (set == "quick") return p;
  add("730 rpm, 108 kPa, -11 K, bore-state supply (warm-up)", 730.0, 108e3, -11.0, 0.0);
  add("1370 rpm, 152 kPa (8 PSI), +13 K, constant supply 0.6 um", 1370.0, 152e3, 13.0, 0.6e-6);
  return p;
}

void print_stats(const char* what, const offline::ErrorStats& s, double target_median,
                 double target_p95) {
  std::printf("    %-36s n %7zu  median %7.3f %%  p95 %7.3f %%  max %8.3f %%", what, s.count,
              100 * s.median, 100 * s.p95, 100 * s.max);
  if (target_median > 0.0) {
    std::printf("   (targets %.0f %% / %.0f %%)", 100 * target_median, 100 * target_p95);
  }
  std::printf("\n");
}

void json_stats(const char* key, const offline::ErrorStats& s, bool comma = true) {
  std::printf("\"%s\": {\"count\": %zu, \"median\": %.6g, \"p95\": %.6g, \"max\": %.6g}%s", key,
              s.count, s.median, s.p95, s.max, comma ? ", " : "");
}

struct ThermalCheck {
  bool ran{false};
  double fe_peak_rise_K{0.0}, rom_peak_rise_K{0.0}, rel{0.0}, max_bore_error_K{0.0};
};

int run_validate(const ValidateOptions& o) {
  const char* me = "ringguard validate";
  models::EngineConfig cfg;
  if (!load_config(me, o.config, cfg)) return 2;
  if (o.thermal && !cfg.sapphire.enabled) {
    std::fprintf(stderr, "%s: --thermal needs [sapphire] enabled = true in %s\n", me,
                 o.config.c_str());
    return 2;
  }
  std::vector<offline::HeldOutPoint> all = held_out_points(o.points);
  std::vector<offline::HeldOutPoint> points;
  for (const int k : o.only) {
    if (k < 1 || k > static_cast<int>(all.size())) {
      std::fprintf(stderr, "%s: --only %d: the '%s' set has points 1 … %zu\n", me, k,
                   o.points.c_str(), all.size());
      return 2;
    }
    points.push_back(all[static_cast<std::size_t>(k - 1)]);
  }
  if (o.only.empty()) points = all;
  const std::string hash = config::config_hash(cfg);

  offline::ValidationSettings vs;
  if (!o.table_grid.empty() && !parse_table_grid(o.table_grid, vs.grid)) {
    std::fprintf(stderr, "%s: --table-grid %s (accepted: %s)\n", me, o.table_grid.c_str(),
                 table_grid_accepted().c_str());
    return 2;
  }
  vs.substeps = o.substeps;
  vs.dead_centre_window_deg = o.dead_centre_window_deg;
  offline::ValidationReport report;
  offline::RingTableReport table_report;
  ThermalCheck th;
  // The thermal scenario's options are checked before any solve (a bad --thermal-duration
  // must not wait for the ring points).
  offline::SapphireModelSetup setup;
  offline::ThermalScenarioOptions so;
  if (o.thermal) {
    try {
      setup = offline::sapphire_model_setup(cfg, offline::gas_side_cycle(cfg));
      so.duration_s = o.thermal_duration_s;
      so.friction_scale = o.friction_scale;
      offline::check_thermal_scenario(cfg, setup.rom.step_s, so);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", me, e.what());
      return 2;
    }
  }
  try {
    Progress tp(!o.quiet, "ring tables");
    const models::RingTables tables = offline::generate_ring_tables(
        cfg, vs.grid,
        [&tp](const offline::RingTableProgress& p) {
          tp(static_cast<int>(p.done), static_cast<int>(p.total));
        },
        o.threads, &table_report);
    std::unique_ptr<Progress> bar;  // one per point and stage
    std::size_t shown = points.size();
    int shown_stage = -1;
    report = offline::validate_estimator(
        cfg, points, vs, &tables, [&](const offline::ValidationProgress& p) {
          const int stage = p.cycle > 0 ? 0 : 1;
          if (p.point != shown || stage != shown_stage) {
            shown = p.point;
            shown_stage = stage;
            const std::string label = "point " + std::to_string(p.point + 1) + "/" +
                                      std::to_string(p.points) +
                                      (stage == 0 ? " full solve" : " estimator ");
            bar = std::make_unique<Progress>(!o.quiet, label);
          }
          if (stage == 0) {
            (*bar)((p.cycle - 1) * p.steps + p.step + 1, p.max_cycles * p.steps);
          } else {
            (*bar)(p.step + 1, p.steps);
          }
        });
    report.tables = table_report;
    if (o.thermal) {
      th.ran = true;
      Progress cyc(!o.quiet, "thermal: cycle solve at the configured point");
      const offline::CycleResult cycle = offline::run_cycles(cfg, [&cyc](const auto& p) {
        cyc((p.cycle - 1) * p.steps + p.step + 1, p.max_cycles * p.steps);
      });
      Progress note(!o.quiet, "");
      const offline::SapphireModel model = offline::build_sapphire_model(
          std::move(setup), [&note](const std::string& s) { note.note("sapphire model: " + s); });
      Progress fe(!o.quiet, "thermal: full FE");
      const offline::ThermalScenarioResult r =
          offline::run_thermal_scenario(cfg, cycle, model, so, [&fe](int d, int t) { fe(d, t); });
      // Peak temperature rise: max over time and the monitoring grid of T(t) − T(0), each
      // model from its own start (both start from the gas-side steady state).
      th.fe_peak_rise_K = r.peak_rise_K;
      th.rom_peak_rise_K = r.rom_peak_rise_K;
      th.rel =
          std::abs(th.rom_peak_rise_K - th.fe_peak_rise_K) / std::max(th.fe_peak_rise_K, 1e-12);
      th.max_bore_error_K = r.max_bore_error_K;
    }
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s: %s\n", me, e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", me, e.what());
    return 4;
  }

  bool met = true;
  for (const auto& p : report.points) {
    met = met && p.h_min.median <= kFilmMedianTarget && p.h_min.p95 <= kFilmP95Target &&
          p.friction_mean_rel <= kFrictionTarget && p.wear_cycle_rel <= kWearTarget;
  }
  if (th.ran) met = met && th.rel <= kPeakRiseTarget;

  if (o.json) {
    std::printf("{\"config\": \"%s\", \"config_hash\": \"%s\", \"targets_met\": %s,\n",
                o.config.c_str(), hash.c_str(), met ? "true" : "false");
    std::printf(
        " \"targets\": {\"h_min_median\": %g, \"h_min_p95\": %g, \"friction_mean\": %g, "
        "\"wear_cycle\": %g, \"peak_rise\": %g},\n",
        kFilmMedianTarget, kFilmP95Target, kFrictionTarget, kWearTarget, kPeakRiseTarget);
    std::printf(
        " \"tables\": {\"solves\": %zu, \"warnings\": %zu, \"wall_s\": %.3f, \"bytes\": %zu},\n",
        table_report.solves, table_report.warnings, table_report.wall_s, report.table_bytes);
    std::printf(" \"dead_centre_window_deg\": %g, \"substeps\": %d,\n \"points\": [",
                o.dead_centre_window_deg, o.substeps);
    for (std::size_t k = 0; k < report.points.size(); ++k) {
      const auto& p = report.points[k];
      std::printf("%s\n  {\"label\": \"%s\", \"cycles\": %d, \"full_solve_s\": %.3f, ",
                  k ? "," : "", p.label.c_str(), p.cycles, p.full_solve_s);
      std::printf(
          "\"estimator_step_us\": %.3f, \"estimator_not_converged\": %d, "
          "\"full_not_converged\": %d, ",
          p.estimator_step_us, p.estimator_not_converged, p.full_not_converged);
      json_stats("h_min", p.h_min);
      json_stats("h_min_dead_centres", p.h_min_dead_centres);
      json_stats("h_min_reference_unconverged", p.h_min_reference_unconverged);
      json_stats("friction_step", p.friction_step);
      json_stats("film_left", p.film_left);
      json_stats("supply", p.supply);
      std::printf(
          "\"friction_mean_rel\": %.6g, \"friction_power_mean_rel\": %.6g, "
          "\"asperity_mean_rel\": %.6g, \"wear_cycle_rel\": %.6g, \"ring_wear_cycle_rel\": %.6g, "
          "\"regime_agreement\": %.6g}",
          p.friction_mean_rel, p.friction_power_mean_rel, p.asperity_mean_rel, p.wear_cycle_rel,
          p.ring_wear_cycle_rel, p.regime_agreement);
    }
    std::printf("],\n ");
    json_stats("h_min_all", report.h_min_all);
    json_stats("h_min_dead_centres_all", report.h_min_dead_centres_all, false);
    if (th.ran) {
      std::printf(
          ",\n \"thermal\": {\"fe_peak_rise_K\": %.6f, \"rom_peak_rise_K\": %.6f, "
          "\"peak_rise_rel\": %.6g, \"max_bore_error_K\": %.6f}",
          th.fe_peak_rise_K, th.rom_peak_rise_K, th.rel, th.max_bore_error_K);
    }
    std::printf("}\n");
    return met ? 0 : 1;
  }

  std::printf("%s (%s): reduced estimator vs full 3-D cycle solve, %d x %d nodes, %.3g° steps\n",
              cfg.name.c_str(), hash.c_str(), cfg.numerics.nodes_around, cfg.numerics.nodes_across,
              cfg.numerics.crank_step_deg);
  std::printf("  ring tables: %zu section solves in %.1f s (%zu not converged), %.2f MiB\n",
              table_report.solves, table_report.wall_s, table_report.warnings,
              report.table_bytes / 1048576.0);
  for (std::size_t k = 0; k < report.points.size(); ++k) {
    const auto& p = report.points[k];
    std::printf("  point %zu: %s\n", k + 1, p.label.c_str());
    std::printf(
        "    %d cycles; full solve %.1f s (%d steps of the last cycle not converged); "
        "estimator %.1f µs/step, %.1f evaluations/step, %d steps not converged\n",
        p.cycles, p.full_solve_s, p.full_not_converged, p.estimator_step_us, p.evaluations_per_step,
        p.estimator_not_converged);
    print_stats("h_min away from dead centres", p.h_min, kFilmMedianTarget, kFilmP95Target);
    print_stats("h_min at dead centres", p.h_min_dead_centres, 0.0, 0.0);
    print_stats("h_min where the full solve failed", p.h_min_reference_unconverged, 0.0, 0.0);
    print_stats("ring friction per step (away)", p.friction_step, 0.0, 0.0);
    print_stats("downstroke film left behind (away)", p.film_left, 0.0, 0.0);
    print_stats("upstroke supply from the bore (away)", p.supply, 0.0, 0.0);
    std::printf(
        "    cycle-mean friction %6.3f %% (target %.0f %%), friction power %6.3f %%, asperity "
        "load %6.3f %%\n",
        100 * p.friction_mean_rel, 100 * kFrictionTarget, 100 * p.friction_power_mean_rel,
        100 * p.asperity_mean_rel);
    std::printf(
        "    wear per cycle: bore %6.3f %% (target %.0f %%), ring %6.3f %%; regime agreement "
        "%.2f %%\n",
        100 * p.wear_cycle_rel, 100 * kWearTarget, 100 * p.ring_wear_cycle_rel,
        100 * p.regime_agreement);
  }
  std::printf("  all points\n");
  print_stats("h_min away from dead centres", report.h_min_all, kFilmMedianTarget, kFilmP95Target);
  print_stats("h_min at dead centres", report.h_min_dead_centres_all, 0.0, 0.0);
  if (th.ran) {
    std::printf(
        "  sapphire: peak temperature rise FE %.3f K, reduced %.3f K: %.2f %% (target %.0f %%); "
        "largest bore difference %.3f K\n",
        th.fe_peak_rise_K, th.rom_peak_rise_K, 100 * th.rel, 100 * kPeakRiseTarget,
        th.max_bore_error_K);
  }
  std::printf("  targets %s\n", met ? "met" : "NOT met");
  return met ? 0 : 1;
}

}  // namespace

void add_validate(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<ValidateOptions>();
  CLI::App* sub = app.add_subcommand(
      "validate",
      "Accuracy of the reduced ring estimator against the full 3-D cycle solve at held-out "
      "operating points (speeds, intake pressures, bore/oil temperatures, supplies, a hot spot "
      "— none a table node): film h_min median / p95 / max away from and at the dead centres "
      "(±window), cycle-mean friction, wear per cycle, regime agreement; with --thermal also "
      "the sapphire reduced model's peak temperature rise against the full FE. The ring tables "
      "are generated from the configuration first. Targets: h_min median ≤ 2 %, p95 ≤ 5 %, "
      "friction ≤ 3 %, wear ≤ 5 %, peak rise ≤ 2 %.\n"
      "Exit codes: 0 every target met, 1 a target missed, 2 bad configuration or options, "
      "4 a solve failed.");
  sub->add_option("-c,--config", opts->config, "engine configuration TOML (tools/config/README.md)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--points", opts->points,
                  "held-out point set: quick (2 points) or standard (4; default)")
      ->check(CLI::IsMember({"quick", "standard"}));
  sub->add_option("--only", opts->only, "run only these points of the set (1-based, repeatable)");
  sub->add_option("--substeps", opts->substeps,
                  "estimator steps per full-solve crank step, 1 … 100 (default 1)")
      ->check(CLI::Range(1, 100));
  sub->add_option("--dead-centre-window", opts->dead_centre_window_deg,
                  "crank degrees either side of each dead centre reported apart, 0 … 45 "
                  "(default 10)")
      ->check(CLI::Range(0.0, 45.0));
  sub->add_option("--threads", opts->threads, "table generation threads (default: all cores)")
      ->check(CLI::Range(0, 1024));
  sub->add_option("--table-grid", opts->table_grid,
                  "ring table grid for studies: FILM,SUPPLY,GAS,SQUEEZE (X nodes, η nodes, G and "
                  "Ŝ intervals; default " +
                      table_grid_text(offline::RingTableGrid{}) + " — offline/ring_tables.hpp)");
  sub->add_flag("--thermal", opts->thermal,
                "also compare the sapphire reduced model with the full FE (needs [sapphire]; "
                "minutes on the optical engine)");
  sub->add_option("--thermal-duration", opts->thermal_duration_s,
                  "seconds of friction heat for --thermal (default 60)");
  sub->add_option("--friction-scale", opts->friction_scale,
                  "factor on the friction heat for --thermal, ≥ 0 (default 1)");
  sub->add_flag("--json", opts->json, "print the report as JSON on stdout");
  sub->add_flag("-q,--quiet", opts->quiet, "no progress on stderr");
  sub->callback([opts, &exit_code] { exit_code = run_validate(*opts); });
}

}  // namespace ringguard::cli
