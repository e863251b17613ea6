// `ringguard cycle`: the full 3-D top-ring cycle solve (dissertation chapters 3–4) of one
// engine configuration (tools/config/README.md), written to an HDF5 result file
// (offline/include/ringguard/offline/cycle_output.hpp gives the layout) with a summary on
// stdout (text, or JSON with --json) and a progress bar on stderr.
//
// The result is written to "<output>.partial" and renamed when complete, so an interrupted
// or failed run never leaves a file that looks finished. Exit codes: 0 solved and every
// step converged; 1 solved, written, but with non-converged steps (see the summary);
// 2 bad configuration or options; 3 cannot write the output.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "commands.hpp"
#include "config/engine_config_toml.hpp"
#include "options.hpp"
#include "ringguard/models/ring_section.hpp"
#include "ringguard/offline/cycle.hpp"
#include "ringguard/offline/cycle_output.hpp"
#include "ringguard/version.hpp"

namespace ringguard::cli {

namespace {

struct CycleOptions {
  std::string config;
  std::string output;
  bool json = false;
  bool quiet = false;
};

// One progress line on stderr, redrawn in place on a terminal, every 10 % otherwise.
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled), tty_(isatty(STDERR_FILENO) == 1) {}
  void operator()(const offline::CycleProgress& p) {
    if (!enabled_) return;
    const int total = p.steps;
    const int done = p.step + 1;
    const int pct = static_cast<int>(100.0 * done / total);
    const bool last = done == total;
    if (tty_) {
      if (pct == last_pct_ && !last) return;
    } else if (!(last || pct / 10 != last_pct_ / 10)) {
      return;
    }
    last_pct_ = pct;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double per_step = elapsed / (static_cast<double>(p.cycle - 1) * total + done);
    const double eta_cycle = per_step * (total - done);
    constexpr int kWidth = 30;
    char bar[kWidth + 1];
    for (int i = 0; i < kWidth; ++i) bar[i] = i < pct * kWidth / 100 ? '#' : '.';
    bar[kWidth] = '\0';
    std::fprintf(stderr,
                 "%scycle %d (of at most %d) [%s] %3d%%  step %d/%d  %.1f s, cycle ETA %.1f s%s",
                 tty_ ? "\r" : "", p.cycle, p.max_cycles, bar, pct, done, total, elapsed, eta_cycle,
                 tty_ ? (last ? "\n" : "") : "\n");
    std::fflush(stderr);
    if (last) last_pct_ = -1;
  }

 private:
  bool enabled_;
  bool tty_;
  int last_pct_{-1};
  std::chrono::steady_clock::time_point start_{std::chrono::steady_clock::now()};
};

std::string regime_json(const offline::CycleSummary& s) {
  std::string out = "{";
  for (int g = 1; g <= 5; ++g) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s\"%s\": %.6f", g > 1 ? ", " : "",
                  models::to_string(static_cast<models::Regime>(g)), s.regime_fraction[g - 1]);
    out += buf;
  }
  return out + "}";
}

int run_cycle(const CycleOptions& o) {
  models::EngineConfig cfg;
  if (!load_config("ringguard cycle", o.config, cfg)) return 2;
  const std::string hash = config::config_hash(cfg);
  const std::string partial = o.output + ".partial";
  {  // fail now, not after the solve, if the output cannot be written
    std::FILE* f = std::fopen(partial.c_str(), "wb");
    if (f == nullptr) {
      std::fprintf(stderr, "ringguard cycle: cannot write %s (folder missing or not writable)\n",
                   partial.c_str());
      return 3;
    }
    std::fclose(f);
  }
  ProgressBar bar(!o.quiet);
  offline::CycleResult r;
  try {
    r = offline::run_cycles(cfg, [&bar](const offline::CycleProgress& p) { bar(p); });
  } catch (const std::exception& e) {
    std::remove(partial.c_str());
    std::fprintf(stderr, "ringguard cycle: %s\n", e.what());
    return 2;
  }
  try {
    offline::write_cycle_h5(partial, r, cfg, {kVersion, hash, o.config});
    std::filesystem::rename(partial, o.output);
  } catch (const std::exception& e) {
    std::remove(partial.c_str());
    std::fprintf(stderr, "ringguard cycle: %s\n", e.what());
    return 3;
  }
  const offline::CycleSummary s = offline::summarize(r, cfg);
  const auto& mb = r.mass.back();
  if (o.json) {
    std::printf(
        "{\"config\": \"%s\", \"config_hash\": \"%s\", \"output\": \"%s\",\n"
        " \"nodes_around\": %d, \"steps\": %d, \"crank_step_deg\": %.6g,\n"
        " \"cycles_run\": %d, \"repeated\": %s, \"repeat_error\": %.6g,\n"
        " \"nonconverged_steps\": %d, \"section_warnings\": %d,\n"
        " \"min_film_m\": %.6e, \"min_film_crank_deg\": %.3f, \"min_film_phi_deg\": %.3f, "
        "\"min_film_uniform\": %s,\n"
        " \"mean_friction_power_W\": %.9g, \"peak_friction_power_W\": %.9g,\n"
        " \"regime_fraction\": %s,\n"
        " \"bore_wear_max_m_per_cycle\": %.6e, \"bore_wear_volume_m3_per_cycle\": %.6e,\n"
        " \"ring_wear_max_m_per_cycle\": %.6e,\n"
        " \"mass_balance\": {\"deposited_m3\": %.6e, \"evaporated_m3\": %.6e, "
        "\"picked_up_m3\": %.6e, \"stored_change_m3\": %.6e, \"residual_rel\": %.3e},\n"
        " \"elastic_pressure_Pa\": %.6g,\n"
        " \"timing_s\": {\"wall\": %.3f, \"sections\": %.3f, \"coupling\": %.3f}}\n",
        o.config.c_str(), hash.c_str(), o.output.c_str(), r.nodes, r.steps, r.crank_step_deg,
        r.cycles_run, r.repeated ? "true" : "false", r.repeat_error, r.nonconverged_steps,
        r.section_warnings, s.min_film_m, s.min_film_crank_deg, s.min_film_phi_deg,
        s.min_film_uniform ? "true" : "false", s.mean_friction_power_W, s.peak_friction_power_W,
        regime_json(s).c_str(), s.bore_wear_max_m, s.bore_wear_volume_m3, s.ring_wear_max_m,
        mb.deposited_m3, mb.evaporated_m3, mb.picked_up_m3, mb.stored_change_m3, mb.residual_rel,
        r.elastic_pressure_Pa, r.wall_s, r.sections_s, r.coupling_s);
  } else {
    std::printf("%s (%s): %d ring nodes x %d face nodes, %d steps of %.3g deg\n", cfg.name.c_str(),
                hash.c_str(), r.nodes, cfg.numerics.nodes_across, r.steps, r.crank_step_deg);
    std::printf("  cycles run        %d, film history %s (change %.2e, tolerance %.1e)\n",
                r.cycles_run, r.repeated ? "repeats" : "DID NOT repeat", r.repeat_error,
                cfg.numerics.repeat_tolerance);
    if (s.min_film_uniform) {
      std::printf("  minimum film      %.3f um at %.1f deg CA, the same all round the ring\n",
                  s.min_film_m * 1e6, s.min_film_crank_deg);
    } else {
      std::printf("  minimum film      %.3f um at %.1f deg CA, ring node %.1f deg\n",
                  s.min_film_m * 1e6, s.min_film_crank_deg, s.min_film_phi_deg);
    }
    std::printf("  friction power    mean %.2f W, peak %.2f W\n", s.mean_friction_power_W,
                s.peak_friction_power_W);
    std::printf(
        "  regimes           FF-HD %.1f%%  PF-HD %.1f%%  FF-mixed %.1f%%  PF-mixed "
        "%.1f%%  boundary %.1f%%\n",
        100 * s.regime_fraction[0], 100 * s.regime_fraction[1], 100 * s.regime_fraction[2],
        100 * s.regime_fraction[3], 100 * s.regime_fraction[4]);
    std::printf("  wear per cycle    bore max %.3e m (%.3e m^3), ring max %.3e m\n",
                s.bore_wear_max_m, s.bore_wear_volume_m3, s.ring_wear_max_m);
    std::printf(
        "  bore oil          deposited %.3e, evaporated %.3e, picked up %.3e m^3; "
        "balance residual %.1e\n",
        mb.deposited_m3, mb.evaporated_m3, mb.picked_up_m3, mb.residual_rel);
    std::printf("  steps not converged %d, section warnings %d\n", r.nonconverged_steps,
                r.section_warnings);
    std::printf("  time              %.2f s (sections %.2f s, coupling %.2f s)\n", r.wall_s,
                r.sections_s, r.coupling_s);
    std::printf("  written           %s\n", o.output.c_str());
  }
  return r.nonconverged_steps > 0 ? 1 : 0;
}

}  // namespace

void add_cycle(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<CycleOptions>();
  CLI::App* sub = app.add_subcommand(
      "cycle",
      "Full 3-D top-ring cycle solve of an engine configuration: 91-node ring FE in the "
      "distorted bore coupled to the face sections, bore oil film with evaporation, wear; "
      "repeats cycles until the bore film state repeats. Writes HDF5.\n"
      "Exit codes: 0 converged, 1 written with non-converged steps, 2 bad configuration or "
      "options, 3 output not writable.");
  sub->add_option("-c,--config", opts->config, "engine configuration TOML (tools/config/README.md)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--output", opts->output, "HDF5 result file to write")->required();
  sub->add_flag("--json", opts->json, "print the summary as JSON on stdout");
  sub->add_flag("-q,--quiet", opts->quiet, "no progress bar on stderr");
  sub->callback([opts, &exit_code] { exit_code = run_cycle(*opts); });
}

}  // namespace ringguard::cli
