// `ringguard section`: one ring-face section of the mixed-lubrication model (dissertation
// chapter 3) — prescribed film (report the load it carries) or prescribed load (solve the
// film) — from flags or a TOML snippet, with a readable summary or JSON.
//
// Precedence: built-in defaults < TOML file (--config) < flags. Every number is checked
// against its accepted range; errors name the flag or file:line and key, and exit with 2.
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <set>
#include <string>

#include <toml++/toml.h>

#include "commands.hpp"
#include "options.hpp"
#include "ringguard/models/greenwood_tripp.hpp"
#include "ringguard/models/lubricant.hpp"
#include "ringguard/models/ring_section.hpp"

namespace ringguard::cli {

namespace {

using models::PressureBoundary;

// Every numeric input: TOML key, unit, accepted range. Defaults below (optical engine top
// ring; PHYSICS.md and the assumptions it asks to state).
constexpr std::array<NumberSpec, 21> kSpecs{{
    {"h_min_m", "m", 0.0, 1e-3, true, false},
    {"load_N_per_m", "N/m", 0.0, 1e6, true, false},
    {"width_m", "m", 1e-4, 1e-2, false, false},
    {"crown_m", "m", 0.0, 1e-4, false, false},
    {"crown_offset_m", "m", -5e-3, 5e-3, false, false},
    {"tilt_rad", "rad", -0.1, 0.1, true, true},
    {"sigma_m", "m (0 = smooth)", 0.0, 1e-5, false, false},
    {"sigma_beta_eta", "", 0.0, 1.0, true, false},
    {"sigma_over_beta", "", 0.0, 1.0, true, false},
    {"modulus_Pa", "Pa (E' of eq. 12)", 0.0, 1e13, true, false},
    {"speed_m_per_s", "m/s", 0.0, 100.0, false, false},
    {"viscosity_Pa_s", "Pa·s", 0.0, 100.0, true, false},
    {"oil_temp_C", "°C (law valid −20 … 200)", -60.0, 400.0, false, false},
    {"p_top_Pa", "Pa gauge", 0.0, 1e8, false, false},
    {"p_bottom_Pa", "Pa gauge", 0.0, 1e8, false, false},
    {"supplied_film_m", "m (0 = fully flooded)", 0.0, 1e-3, false, false},
    {"squeeze_m_per_s", "m/s (dh_min/dt, < 0 approaching)", -10.0, 10.0, false, false},
    {"boundary_friction", "", 0.0, 1.0, false, false},
    {"nodes", "", 5.0, static_cast<double>(models::kMaxSectionNodes), false, false},
    {"tolerance", "(relative load residual)", 1e-12, 0.01, false, false},
    {"regime_share", "", 0.0, 0.5, false, true},
}};

const NumberSpec* find_spec(const std::string& key) {
  for (const auto& s : kSpecs) {
    if (key == s.key) return &s;
  }
  return nullptr;
}

std::string flag_of(const char* key) {
  std::string f = std::string("--") + key;
  for (auto& c : f) {
    if (c == '_') c = '-';
  }
  return f;
}

struct SectionOptions {
  std::string config;
  std::map<std::string, std::string> flags;  // key → text given on the command line
  std::string direction;                     // "up" | "down"
  std::string boundary;                      // "half-sommerfeld" | "reynolds"
  bool json = false;
};

struct Values {
  std::map<std::string, double> num{
      {"width_m", 1.2e-3},  // assumption: top-ring axial width (dissertation silent)
      {"crown_m", 6e-6},    // assumption: barrel crown height
      {"crown_offset_m", 0.0},    {"tilt_rad", 0.0},
      {"sigma_m", 0.2e-6},  // ring-dominated σ on polished sapphire (PHYSICS.md)
      {"sigma_beta_eta", 0.04},   {"sigma_over_beta", 1e-3},
      {"speed_m_per_s", 5.0},     {"oil_temp_C", 100.0},
      {"p_top_Pa", 0.0},          {"p_bottom_Pa", 0.0},
      {"supplied_film_m", 0.0},   {"squeeze_m_per_s", 0.0},
      {"boundary_friction", 0.1}, {"nodes", 101.0},
      {"tolerance", 1e-6},        {"regime_share", 0.01},
  };
  std::string direction = "up";
  std::string boundary = "half-sommerfeld";
  std::set<std::string> given;  // keys set by the TOML file or a flag
  bool has(const char* k) const { return num.count(k) != 0; }
};

bool set_choice(const std::string& key, const std::string& v, const std::string& where, Values& out,
                std::string& error) {
  if (key == "direction") {
    if (v != "up" && v != "down") {
      error = where + ": direction = '" + v + "' (accepted: up, down)";
      return false;
    }
    out.direction = v;
    return true;
  }
  if (v != "half-sommerfeld" && v != "reynolds") {
    error = where + ": boundary = '" + v + "' (accepted: half-sommerfeld, reynolds)";
    return false;
  }
  out.boundary = v;
  return true;
}

bool load_toml(const std::string& path, Values& out, std::string& error) {
  toml::table tbl;
  try {
    tbl = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    error =
        path + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description());
    return false;
  }
  for (const auto& [k, node] : tbl) {
    const std::string key(k.str());
    const std::string where = path + ":" + std::to_string(node.source().begin.line);
    if (key == "direction" || key == "boundary") {
      const auto s = node.value<std::string>();
      if (!s) {
        error = where + ": " + key + " must be a string";
        return false;
      }
      if (!set_choice(key, *s, where, out, error)) return false;
      continue;
    }
    const NumberSpec* spec = find_spec(key);
    if (spec == nullptr) {
      error = where + ": unknown key '" + key + "' (see `ringguard section --help`)";
      return false;
    }
    const auto v = node.value<double>();
    if (!v) {
      error = where + ": " + key + " must be a number (" + range_text(*spec) + ")";
      return false;
    }
    if (!check_range(*spec, *v, key, where, error)) return false;
    out.num[key] = *v;
    out.given.insert(key);
  }
  return true;
}

void print_array(const char* name, const double* v, int n) {
  std::printf(", \"%s\": [", name);
  for (int i = 0; i < n; ++i) std::printf("%s%.9g", i == 0 ? "" : ", ", v[i]);
  std::printf("]");
}

int run(const SectionOptions& o) {
  Values val;
  std::string error;
  if (!o.config.empty() && !load_toml(o.config, val, error)) {
    std::fprintf(stderr, "ringguard section: %s\n", error.c_str());
    return 2;
  }
  for (const auto& [key, text] : o.flags) {
    double v = 0.0;
    if (!parse_number(*find_spec(key), text, flag_of(key.c_str()), "", v, error)) {
      std::fprintf(stderr, "ringguard section: %s\n", error.c_str());
      return 2;
    }
    val.num[key] = v;
    val.given.insert(key);
  }
  if (!o.direction.empty() && !set_choice("direction", o.direction, "--direction", val, error)) {
    std::fprintf(stderr, "ringguard section: %s\n", error.c_str());
    return 2;
  }
  if (!o.boundary.empty() && !set_choice("boundary", o.boundary, "--boundary", val, error)) {
    std::fprintf(stderr, "ringguard section: %s\n", error.c_str());
    return 2;
  }
  const bool by_film = val.has("h_min_m");
  const bool by_load = val.has("load_N_per_m");
  if (by_film == by_load) {
    std::fprintf(stderr,
                 "ringguard section: give exactly one of --h-min-m (report the load it carries) "
                 "or --load-N-per-m (solve the film)\n");
    return 2;
  }
  if (val.given.count("viscosity_Pa_s") != 0 && val.given.count("oil_temp_C") != 0) {
    std::fprintf(stderr, "ringguard section: give --viscosity-Pa-s or --oil-temp-C, not both\n");
    return 2;
  }
  auto& n = val.num;
  const double width = n["width_m"];
  if (std::abs(n["crown_offset_m"]) >= 0.5 * width) {
    std::fprintf(stderr, "ringguard section: crown_offset_m = %g must be within ±width/2 = %g m\n",
                 n["crown_offset_m"], 0.5 * width);
    return 2;
  }
  if (std::floor(n["nodes"]) != n["nodes"]) {
    std::fprintf(stderr, "ringguard section: nodes = %g must be a whole number\n", n["nodes"]);
    return 2;
  }

  models::SectionInputs in;
  in.profile = models::FaceProfile::barrel(width, n["crown_m"], n["crown_offset_m"], n["tilt_rad"]);
  const double speed = n["speed_m_per_s"];
  in.ring_velocity_m_per_s = val.direction == "up" ? -speed : speed;
  models::Lubricant oil;
  double temp_C = n["oil_temp_C"];
  bool temp_in_range = true;
  if (val.has("viscosity_Pa_s")) {
    in.viscosity_Pa_s = n["viscosity_Pa_s"];
  } else {
    const auto mu = models::viscosity(oil, temp_C + 273.15);
    in.viscosity_Pa_s = mu.dynamic_Pa_s;
    temp_in_range = mu.in_range;
    in.viscosity_in_range = mu.in_range;
  }
  const double modulus = val.has("modulus_Pa")
                             ? n["modulus_Pa"]
                             : models::composite_modulus_Pa(210e9, 0.3, 345e9, 0.27);
  in.contact = {n["sigma_m"], n["sigma_beta_eta"], n["sigma_over_beta"], modulus};
  in.boundary_friction_coefficient = n["boundary_friction"];
  in.pressure_top_Pa = n["p_top_Pa"];
  in.pressure_bottom_Pa = n["p_bottom_Pa"];
  in.supplied_film_m = n["supplied_film_m"];
  in.squeeze_rate_m_per_s = n["squeeze_m_per_s"];
  in.boundary =
      val.boundary == "reynolds" ? PressureBoundary::kReynolds : PressureBoundary::kHalfSommerfeld;
  in.nodes = static_cast<int>(n["nodes"]);
  in.tolerance = n["tolerance"];
  in.regime_share = n["regime_share"];
  in.ring_wear = models::kNitridedSteelRing;
  in.bore_wear = models::kSapphireBore;

  models::gt_tables_init();
  auto solver = std::make_unique<models::RingSectionSolver>();
  auto r = std::make_unique<models::SectionResult>();
  models::SectionStatus st;
  if (by_load) {
    in.applied_load_N_per_m = n["load_N_per_m"];
    st = solver->solve_load(in, *r);
  } else {
    st = solver->solve_film(in, n["h_min_m"], *r);
  }
  if (st == models::SectionStatus::kInvalidInput) {
    std::fprintf(stderr, "ringguard section: the solver refused the inputs (invalid_input)\n");
    return 2;
  }
  const double total = r->load_hydro_N_per_m + r->load_asperity_N_per_m;
  double h_b = r->h_b_m;
  if (!std::isfinite(h_b)) {
    in.applied_load_N_per_m = total;
    h_b = total > 0.0 ? solver->critical_film_m(in) : 0.0;
  }
  const double sigma = in.contact.sigma_m;
  if (o.json) {
    std::printf(
        "{\"status\": \"%s\", \"regime\": \"%s\", \"regime_number\": %d, \"iterations\": %d",
        models::to_string(st), models::to_string(r->regime), static_cast<int>(r->regime),
        r->iterations);
    std::printf(", \"h_min_m\": %.9g, \"h0_m\": %.9g, \"h_b_m\": %.9g, \"x1_over_b\": %.9g",
                r->h_min_m, r->h0_m, h_b, r->x1_over_b);
    std::printf(", \"starved\": %s, \"load_hydro_N_per_m\": %.9g, \"load_asperity_N_per_m\": %.9g",
                r->starved ? "true" : "false", r->load_hydro_N_per_m, r->load_asperity_N_per_m);
    std::printf(", \"residual_rel\": %.3g, \"friction_N_per_m\": %.9g", r->residual_rel,
                r->friction_N_per_m);
    std::printf(", \"friction_viscous_N_per_m\": %.9g, \"friction_boundary_N_per_m\": %.9g",
                r->friction_viscous_N_per_m, r->friction_boundary_N_per_m);
    std::printf(", \"friction_power_W_per_m\": %.9g, \"film_left_m\": %.9g",
                r->friction_power_W_per_m, r->film_left_m);
    std::printf(", \"inlet_flux_m2_per_s\": %.9g, \"stiffness_N_per_m2\": %.9g",
                r->inlet_flux_m2_per_s, r->stiffness_N_per_m2);
    std::printf(", \"ring_wear_rate_m2_per_s\": %.9g, \"bore_wear_rate_m2_per_s\": %.9g",
                r->ring_wear_rate_m2_per_s, r->bore_wear_rate_m2_per_s);
    std::printf(", \"viscosity_Pa_s\": %.9g, \"viscosity_in_range\": %s", in.viscosity_Pa_s,
                temp_in_range ? "true" : "false");
    print_array("x_m", r->x_m.data(), r->n);
    print_array("film_m", r->film_m.data(), r->n);
    print_array("pressure_Pa", r->pressure_Pa.data(), r->n);
    std::printf("}\n");
  } else {
    char motion[96];
    if (speed > 0.0) {
      std::snprintf(motion, sizeof motion, "%s at %.3f m/s, %s",
                    val.direction == "up" ? "upstroke" : "downstroke", speed,
                    in.supplied_film_m > 0.0 ? "starved inlet possible" : "fully flooded inlet");
    } else {
      std::snprintf(motion, sizeof motion, "no sliding (dead centre: squeeze only, flooded)");
    }
    std::printf("ring section: %s, %d nodes, %s\n",
                val.boundary == "reynolds" ? "Reynolds" : "half-Sommerfeld", in.nodes, motion);
    std::printf("  face      width %.3f mm, barrel crown %.2f µm, offset %.3f mm, tilt %g rad\n",
                width * 1e3, n["crown_m"] * 1e6, n["crown_offset_m"] * 1e3, n["tilt_rad"]);
    if (val.has("viscosity_Pa_s")) {
      std::printf("  oil       μ = %.3f mPa·s (given)\n", in.viscosity_Pa_s * 1e3);
    } else {
      std::printf("  oil       μ = %.3f mPa·s (SAE 5W-30 Vogel law at %.1f °C%s)\n",
                  in.viscosity_Pa_s * 1e3, temp_C,
                  temp_in_range ? "" : ", OUTSIDE its valid range −20 … 200 °C");
    }
    if (sigma > 0.0) {
      std::printf("  contact   σ = %.3f µm, σβη %.3f, σ/β %.1e, E' = %.1f GPa\n", sigma * 1e6,
                  in.contact.sigma_beta_eta, in.contact.sigma_over_beta, modulus * 1e-9);
    } else {
      std::printf("  contact   smooth surfaces (σ = 0): no asperity load\n");
    }
    std::printf("  edges     p_top %.4g Pa, p_bottom %.4g Pa; squeeze dh/dt %.3g m/s\n",
                in.pressure_top_Pa, in.pressure_bottom_Pa, in.squeeze_rate_m_per_s);
    if (in.supplied_film_m > 0.0) {
      std::printf("  supply    h̄ = %.3f µm on the bore ahead of the ring\n",
                  in.supplied_film_m * 1e6);
    }
    std::printf("result: %s after %d film evaluations\n", models::to_string(st), r->iterations);
    std::printf("  regime             %s (%d of the five in §3.4)\n", models::to_string(r->regime),
                static_cast<int>(r->regime));
    std::printf("  h_min              %.4f µm", r->h_min_m * 1e6);
    if (sigma > 0.0) std::printf("   (h/σ = %.3f)", r->h_min_m / sigma);
    std::printf("\n  h0 (dp/dx = 0)     %.4f µm\n", r->h0_m * 1e6);
    std::printf("  h_b                %.4f µm (asperities alone carry %.4g N/m)\n", h_b * 1e6,
                total);
    std::printf("  x1/b               %.4f%s\n", r->x1_over_b, r->starved ? " (starved)" : "");
    std::printf("  load               %.4g N/m = hydrodynamic %.4g + asperity %.4g (%.1f %%)\n",
                total, r->load_hydro_N_per_m, r->load_asperity_N_per_m,
                total > 0.0 ? 100.0 * r->load_asperity_N_per_m / total : 0.0);
    if (by_load) std::printf("  residual           %.2e of the applied load\n", r->residual_rel);
    std::printf("  friction           %.4g N/m (viscous %.4g, boundary %.4g), power %.4g W/m\n",
                r->friction_N_per_m, r->friction_viscous_N_per_m, r->friction_boundary_N_per_m,
                r->friction_power_W_per_m);
    std::printf("  film left on bore  %.4f µm\n", r->film_left_m * 1e6);
    std::printf("  wear rate          ring %.3e, bore %.3e m³/s per m of circumference\n",
                r->ring_wear_rate_m2_per_s, r->bore_wear_rate_m2_per_s);
  }
  return st == models::SectionStatus::kConverged || st == models::SectionStatus::kOutOfTableRange ||
                 st == models::SectionStatus::kDetachmentLimit
             ? 0
             : 1;
}

}  // namespace

void add_section(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<SectionOptions>();
  auto* cmd = app.add_subcommand(
      "section",
      "Mixed lubrication of one top-ring face section (averaged Reynolds eq. 5, Greenwood–Tripp "
      "eq. 11, starvation §3.5, five regimes §3.4, Archard eq. 1). Give --h-min-m to get the "
      "load a film carries, or --load-N-per-m to solve the film. Exit code 0: converged (or "
      "out of a property law's range, or at the film-detachment limit); 1: not converged or no "
      "equilibrium; 2: bad input.");
  cmd->add_option("--config", opts->config,
                  "TOML snippet with any of the keys below (flag name with '_' for '-'); flags "
                  "override it")
      ->check(CLI::ExistingFile);
  const std::map<std::string, std::string> help{
      {"h_min_m", "prescribed minimum film h_min"},
      {"load_N_per_m", "prescribed applied load F_R per unit circumference"},
      {"width_m", "ring axial width b (default 1.2e-3, assumption)"},
      {"crown_m", "barrel crown height δ (default 6e-6, assumption)"},
      {"crown_offset_m", "crown position from mid-width, towards the bottom edge (default 0)"},
      {"tilt_rad", "ring twist / piston tilt angle (default 0)"},
      {"sigma_m", "composite RMS roughness σ (default 0.2e-6)"},
      {"sigma_beta_eta", "σβη (default 0.04)"},
      {"sigma_over_beta", "σ/β (default 1e-3)"},
      {"modulus_Pa", "composite modulus E' (default steel on sapphire, 142.4e9)"},
      {"speed_m_per_s", "sliding speed |U| (default 5)"},
      {"viscosity_Pa_s", "dynamic viscosity μ (default: from --oil-temp-C)"},
      {"oil_temp_C", "oil temperature for the SAE 5W-30 Vogel law (default 100)"},
      {"p_top_Pa", "gauge pressure at the top (combustion-side) edge (default 0)"},
      {"p_bottom_Pa", "gauge pressure at the bottom edge (default 0)"},
      {"supplied_film_m", "oil film h̄ on the bore ahead of the ring (default 0 = flooded)"},
      {"squeeze_m_per_s", "squeeze rate dh_min/dt (default 0)"},
      {"boundary_friction", "boundary friction coefficient μ_b (default 0.1)"},
      {"nodes", "nodes across the face (default 101)"},
      {"tolerance", "relative load residual (default 1e-6)"},
      {"regime_share", "load share below which a component counts as absent (default 0.01)"},
  };
  for (const auto& s : kSpecs) {
    const std::string key = s.key;
    const std::string text = help.at(key) + "; accepted " + range_text(s);
    cmd->add_option_function<std::string>(
        flag_of(s.key), [opts, key](const std::string& v) { opts->flags[key] = v; }, text);
  }
  cmd->add_option("--direction", opts->direction,
                  "ring motion: up (towards the combustion chamber; default) or down");
  cmd->add_option("--boundary", opts->boundary,
                  "pressure boundary condition: half-sommerfeld (default, eq. 9) or reynolds "
                  "(eq. 10)");
  cmd->add_flag("--json", opts->json, "print one JSON object instead of the summary");
  cmd->callback([opts, &exit_code] { exit_code = run(*opts); });
}

}  // namespace ringguard::cli
