// `ringguard thermal`: the sapphire cylinder's heat-input scenario of one engine configuration
// (offline/include/ringguard/offline/sapphire_model.hpp): a cycle solve for the ring's friction
// heat, the cycle-averaged gas side, the full nonlinear FE and the reduced model on the same
// inputs, both reported with their difference; optionally written to HDF5 (layout in
// sapphire_model.hpp, schema "ringguard.thermal/1") for `ringguard plot`.
//
// The file is written to "<output>.partial" and renamed when complete. Exit codes: 0 done;
// 2 bad configuration or options (including a configuration without [sapphire] enabled);
// 3 cannot write the output; 4 a solve failed.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "commands.hpp"
#include "config/engine_config_toml.hpp"
#include "options.hpp"
#include "progress.hpp"
#include "ringguard/offline/cycle.hpp"
#include "ringguard/offline/sapphire_model.hpp"
#include "ringguard/offline/thermal_loads.hpp"
#include "ringguard/version.hpp"

namespace ringguard::cli {

namespace {

struct ThermalOptions {
  std::string config;
  std::string output;
  double duration_s{60.0};
  double interval_s{1.0};
  double friction_scale{1.0};
  bool no_richardson{false};
  bool json{false};
  bool quiet{false};
};

const char* criterion_name(int c) {
  return models::to_string(static_cast<models::RiskCriterion>(c));
}

int run_thermal(const ThermalOptions& o) {
  const char* me = "ringguard thermal";
  models::EngineConfig cfg;
  if (!load_config(me, o.config, cfg)) return 2;
  if (!cfg.sapphire.enabled) {
    std::fprintf(stderr,
                 "%s: %s has no sapphire cylinder ([sapphire] enabled = true is needed; "
                 "tools/config/README.md)\n",
                 me, o.config.c_str());
    return 2;
  }
  const std::string hash = config::config_hash(cfg);
  const std::string partial = o.output.empty() ? std::string() : o.output + ".partial";
  if (!partial.empty()) {  // fail now, not after the solves, if the output cannot be written
    std::FILE* f = std::fopen(partial.c_str(), "wb");
    if (f == nullptr) {
      std::fprintf(stderr, "%s: cannot write %s (folder missing or not writable)\n", me,
                   partial.c_str());
      return 3;
    }
    std::fclose(f);
  }
  const auto drop_partial = [&partial] {
    if (!partial.empty()) std::remove(partial.c_str());
  };
  offline::ThermalScenarioOptions so;
  so.duration_s = o.duration_s;
  so.output_interval_s = o.interval_s;
  so.friction_scale = o.friction_scale;
  so.richardson = !o.no_richardson;

  offline::CycleResult cycle;
  offline::SapphireModel model;
  offline::ThermalScenarioResult r;
  offline::GasSideCycle gas;
  int stage = 2;  // exit code for a failure: 2 while inputs are checked, 4 once solving
  try {
    // Options first (cheap), so that a bad --interval does not wait for the solves.
    gas = offline::gas_side_cycle(cfg);
    offline::SapphireModelSetup setup = offline::sapphire_model_setup(cfg, gas);
    offline::check_thermal_scenario(cfg, setup.rom.step_s, so);
    stage = 4;
    Progress cyc(!o.quiet, "cycle solve (ring friction heat)");
    cycle = offline::run_cycles(cfg, [&cyc](const offline::CycleProgress& p) {
      cyc((p.cycle - 1) * p.steps + p.step + 1, p.max_cycles * p.steps);
    });
    Progress building(!o.quiet, "");
    building.note("cycle solve: " + std::to_string(cycle.cycles_run) + " cycles, " +
                  std::to_string(cycle.nonconverged_steps) + " steps not converged");
    model = offline::build_sapphire_model(std::move(setup), [&building](const std::string& s) {
      building.note("sapphire model: " + s);
    });
    Progress fe(!o.quiet, "full FE (nonlinear k(T))");
    r = offline::run_thermal_scenario(cfg, cycle, model, so, [&fe](int d, int t) { fe(d, t); });
  } catch (const std::exception& e) {
    drop_partial();
    std::fprintf(stderr, "%s: %s\n", me, e.what());
    return stage;
  }
  if (!partial.empty()) {
    try {
      offline::write_thermal_h5(partial, model, r, so, {kVersion, cfg.name, hash, o.config});
      std::filesystem::rename(partial, o.output);
    } catch (const std::exception& e) {
      drop_partial();
      std::fprintf(stderr, "%s: %s\n", me, e.what());
      return 3;
    }
  }
  const auto& g = model.fe->geometry();
  const auto& rom = model.rom;
  const double rise = std::max(r.peak_rise_K, 1e-12);
  const double peak_s = std::max(r.peak_stress_Pa, 1e-12);
  const std::size_t last = r.time_s.size() - 1;
  double rich = 0.0;
  for (double c : r.richardson_change_K) rich = std::max(rich, c);
  if (o.json) {
    std::printf(
        "{\"config\": \"%s\", \"config_hash\": \"%s\", \"output\": \"%s\",\n"
        " \"mesh\": [%d, %d, %d], \"fe_nodes\": %d, \"zones\": %d, \"rom_order\": %d, "
        "\"rom_intermediate_order\": %d, \"rom_step_s\": %.6g, \"monitoring_nodes\": %zu, "
        "\"wall_pairs\": %zu, \"stress_points\": %d, \"camera_zones\": %d,\n"
        " \"duration_s\": %.6g, \"friction_scale\": %.6g, \"friction_power_W\": %.9g, "
        "\"gas_heat_in_W\": %.6g,\n"
        " \"fe\": {\"initial_max_bore_K\": %.6f, \"final_max_bore_K\": %.6f, \"peak_rise_K\": "
        "%.6f, "
        "\"final_max_wall_dT_K\": %.6f, \"final_max_principal_Pa\": %.6e, \"peak_stress_Pa\": "
        "%.6e, "
        "\"final_risk_index\": %.6f, \"final_risk_criterion\": \"%s\"},\n"
        " \"rom\": {\"final_max_bore_K\": %.6f, \"final_max_wall_dT_K\": %.6f, "
        "\"final_max_principal_Pa\": %.6e, \"final_risk_index\": %.6f, "
        "\"final_risk_criterion\": \"%s\"},\n"
        " \"difference\": {\"bore_K\": %.6f, \"bore_rel_rise\": %.6f, \"wall_dT_K\": %.6f, "
        "\"stress_Pa\": %.6e, \"stress_rel_peak\": %.6f},\n"
        " \"zone_projection_K\": %.6f, \"reduction_error_K\": %.6f, "
        "\"stress_reduction_error_Pa\": %.6e,\n"
        " \"richardson_change_K\": %.6f, \"fe_steps\": %d,\n"
        " \"timing_s\": {\"cycle\": %.3f, \"model_build\": %.3f, \"fe\": %.3f, \"rom\": %.3f}}\n",
        o.config.c_str(), hash.c_str(), o.output.c_str(), g.n_theta, g.n_z, g.n_r,
        model.fe->node_count(), rom.zone_count, rom.order, rom.intermediate_order, rom.step_s,
        rom.surface_outputs.size(), rom.wall_inner_outputs.size(), rom.stress_point_count,
        static_cast<int>(rom.camera_output.rows()), so.duration_s, so.friction_scale,
        r.friction_power_W, r.gas_heat_in_W, r.initial_max_bore_K, r.fe_max_bore_K[last],
        r.peak_rise_K, r.fe_max_wall_dT_K[last], r.fe_max_principal_Pa[last], r.peak_stress_Pa,
        r.fe_risk_index[last], criterion_name(r.fe_risk_criterion[last]), r.rom_max_bore_K[last],
        r.rom_max_wall_dT_K[last], r.rom_max_principal_Pa[last], r.rom_risk_index[last],
        criterion_name(r.rom_risk_criterion[last]), r.max_bore_error_K, r.max_bore_error_K / rise,
        r.max_wall_error_K, r.max_stress_error_Pa, r.max_stress_error_Pa / peak_s,
        r.max_zone_projection_K, r.max_reduction_error_K, r.max_stress_reduction_error_Pa, rich,
        r.fe_steps, cycle.wall_s, model.build_s, r.fe_s, r.rom_s);
    return 0;
  }
  std::printf("%s (%s): sapphire cylinder, friction heat on at t = 0 for %.0f s (x %.2f)\n",
              cfg.name.c_str(), hash.c_str(), so.duration_s, so.friction_scale);
  std::printf("  FE mesh           %d x %d x %d (%d nodes), step %.3g s%s\n", g.n_theta, g.n_z,
              g.n_r, model.fe->node_count(), cfg.sapphire.thermal_time_step_s,
              so.richardson ? " and half of it, Richardson" : "");
  std::printf(
      "  reduced model     order %d (intermediate %d), %d zones, step %.3g s; %zu monitoring "
      "nodes, %zu wall pairs, %d stress points, %d camera zones\n",
      rom.order, rom.intermediate_order, rom.zone_count, rom.step_s, rom.surface_outputs.size(),
      rom.wall_inner_outputs.size(), rom.stress_point_count,
      static_cast<int>(rom.camera_output.rows()));
  std::printf("  heat into bore    friction %.2f W (cycle mean), gas side %.2f W at the start\n",
              r.friction_power_W, r.gas_heat_in_W);
  std::printf("                    %12s %12s %12s\n", "FE", "reduced", "difference");
  std::printf("  max bore T        %9.2f °C %9.2f °C %9.3f K   (start %.2f °C, rise %.2f K)\n",
              r.fe_max_bore_K[last] - 273.15, r.rom_max_bore_K[last] - 273.15,
              r.rom_max_bore_K[last] - r.fe_max_bore_K[last], r.initial_max_bore_K - 273.15,
              r.peak_rise_K);
  std::printf("  max wall dT       %10.3f K %10.3f K %9.3f K\n", r.fe_max_wall_dT_K[last],
              r.rom_max_wall_dT_K[last], r.rom_max_wall_dT_K[last] - r.fe_max_wall_dT_K[last]);
  std::printf("  max principal σ   %8.3f MPa %8.3f MPa %7.3f MPa\n",
              r.fe_max_principal_Pa[last] / 1e6, r.rom_max_principal_Pa[last] / 1e6,
              (r.rom_max_principal_Pa[last] - r.fe_max_principal_Pa[last]) / 1e6);
  std::printf("  risk index        %6.4f (%s)   %6.4f (%s)\n", r.fe_risk_index[last],
              criterion_name(r.fe_risk_criterion[last]), r.rom_risk_index[last],
              criterion_name(r.rom_risk_criterion[last]));
  std::printf(
      "  largest difference over time: bore %.3f K (%.2f %% of the %.2f K rise), wall dT %.3f K, "
      "stress %.3f MPa (%.2f %% of the %.2f MPa peak)\n",
      r.max_bore_error_K, 100.0 * r.max_bore_error_K / rise, r.peak_rise_K, r.max_wall_error_K,
      r.max_stress_error_Pa / 1e6, 100.0 * r.max_stress_error_Pa / peak_s, r.peak_stress_Pa / 1e6);
  std::printf(
      "  bore difference split: friction as zone means instead of the exact map %.3f K (FE vs "
      "FE), reduction %.3f K (reduced vs that FE); stress reduction %.3f MPa (%.2f %% of the "
      "peak)\n",
      r.max_zone_projection_K, r.max_reduction_error_K, r.max_stress_reduction_error_Pa / 1e6,
      100.0 * r.max_stress_reduction_error_Pa / peak_s);
  std::printf("  FE time-step uncertainty (Richardson change) %.3f K\n", rich);
  std::printf("  time              cycle %.1f s, model build %.1f s, FE %.1f s, reduced %.2f s\n",
              cycle.wall_s, model.build_s, r.fe_s, r.rom_s);
  if (!o.output.empty()) std::printf("  written           %s\n", o.output.c_str());
  return 0;
}

}  // namespace

void add_thermal(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<ThermalOptions>();
  CLI::App* sub = app.add_subcommand(
      "thermal",
      "Sapphire cylinder heat-input scenario: from the gas-side steady state, the ring's "
      "cycle-mean friction heat (from a cycle solve) switched on at t = 0; the full nonlinear "
      "FE and the reduced model on the same inputs, with temperatures, through-wall dT, "
      "stresses and the risk index of both and their difference. Optional HDF5 for "
      "`ringguard plot`.\n"
      "Exit codes: 0 done, 2 bad configuration or options, 3 output not writable, 4 a solve "
      "failed.");
  sub->add_option("-c,--config", opts->config,
                  "engine configuration TOML with [sapphire] enabled (tools/config/README.md)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--output", opts->output, "HDF5 file to write (schema ringguard.thermal/1)");
  sub->add_option("--duration", opts->duration_s,
                  "seconds of friction heat; a whole number of --interval (default 60)");
  char interval_help[200];
  std::snprintf(interval_help, sizeof interval_help,
                "comparison interval, s; a whole number of sapphire.thermal_time_step_s and of "
                "the reduced model's step (%g s) (default 1)",
                offline::SapphireModelOptions{}.rom.step_s);
  sub->add_option("--interval", opts->interval_s, interval_help);
  sub->add_option("--friction-scale", opts->friction_scale,
                  "factor on the cycle's friction heat, ≥ 0, e.g. 10 for a scuffing-level "
                  "load (default 1)");
  sub->add_flag("--no-richardson", opts->no_richardson,
                "FE truth at the configured step only (a third of the FE time)");
  sub->add_flag("--json", opts->json, "print the summary as JSON on stdout");
  sub->add_flag("-q,--quiet", opts->quiet, "no progress on stderr");
  sub->callback([opts, &exit_code] { exit_code = run_thermal(*opts); });
}

}  // namespace ringguard::cli
