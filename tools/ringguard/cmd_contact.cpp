// `ringguard contact`: Greenwood–Tripp asperity contact at one clearance, eqs. (11)–(13):
// F_2 and F_5/2 (exact and the RT table), the composite modulus E' (eq. (12)) and the
// asperity pressure p_a for a given roughness.
//
// Numbers are read as text and checked here, so that every bad value — not a number, not
// finite, out of range, or an inconsistent combination — is reported with the option, the
// value and the accepted range, and exits with code 2.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "options.hpp"
#include "ringguard/models/greenwood_tripp.hpp"

namespace ringguard::cli {

namespace {

// Defaults (PHYSICS.md, "Greenwood–Tripp asperity contact"): the ring dominates σ on a
// polished sapphire bore; σβη and σ/β mid-range of the typical 0.03–0.06 and 1e-4–1e-2;
// a steel ring (210 GPa, ν 0.3) on sapphire (345 GPa, ν ≈ 0.27, the middle of 0.25–0.29).
struct ContactOptions {
  std::string lambda;
  std::string sigma_m = "0.2e-6";
  std::string sigma_beta_eta = "0.04";
  std::string sigma_over_beta = "1e-3";
  std::string modulus_Pa;
  std::string e1_Pa = "210e9";
  std::string nu1 = "0.3";
  std::string e2_Pa = "345e9";
  std::string nu2 = "0.27";
  bool json = false;
  bool material_given = false;  // any of --e1-Pa --nu1 --e2-Pa --nu2 on the command line
};

// Accepted ranges, also quoted in --help.
constexpr NumberSpec kLambdaRange{"lambda", "", -100.0, 100.0, false, false, "-100 … 100"};
constexpr NumberSpec kSigmaRange{
    "sigma_m", "m", 0.0, 1e-4, false, false, "0 … 1e-4 m (0 = smooth)"};
constexpr NumberSpec kSigmaBetaEtaRange{"sigma_beta_eta", "", 0.0, 1.0, true, false, "0 < σβη ≤ 1"};
constexpr NumberSpec kSigmaOverBetaRange{"sigma_over_beta", "", 0.0, 1.0, true, false,
                                         "0 < σ/β ≤ 1"};
constexpr NumberSpec kModulusRange{"modulus_Pa", "Pa", 0.0, 1e13, true, false, "0 < E ≤ 1e13 Pa"};
constexpr NumberSpec kPoissonRange{"nu", "", -1.0, 0.5, true, false, "-1 < ν ≤ 0.5"};

// Parses `text` as a finite number within `r`; on failure prints why and returns false.
bool parse(const char* option, const std::string& text, const NumberSpec& r, double& out) {
  std::string error;
  if (parse_number(r, text, option, "", out, error)) return true;
  std::fprintf(stderr, "ringguard contact: %s\n", error.c_str());
  return false;
}

int run(const ContactOptions& o) {
  if (o.lambda.empty()) {
    std::fprintf(stderr, "ringguard contact: --lambda is required (h/σ, accepted: %s)\n",
                 kLambdaRange.accepted);
    return 2;
  }
  if (!o.modulus_Pa.empty() && o.material_given) {
    std::fprintf(stderr,
                 "ringguard contact: give either --modulus-Pa (E') or the materials "
                 "(--e1-Pa --nu1 --e2-Pa --nu2), not both\n");
    return 2;
  }
  double lambda = 0.0;
  models::AsperityContact c{};
  bool ok = parse("--lambda", o.lambda, kLambdaRange, lambda);
  ok = parse("--sigma-m", o.sigma_m, kSigmaRange, c.sigma_m) && ok;
  ok = parse("--sigma-beta-eta", o.sigma_beta_eta, kSigmaBetaEtaRange, c.sigma_beta_eta) && ok;
  ok = parse("--sigma-over-beta", o.sigma_over_beta, kSigmaOverBetaRange, c.sigma_over_beta) && ok;
  double e1 = 0.0;
  double nu1 = 0.0;
  double e2 = 0.0;
  double nu2 = 0.0;
  if (!o.modulus_Pa.empty()) {
    ok = parse("--modulus-Pa", o.modulus_Pa, kModulusRange, c.composite_modulus_Pa) && ok;
  } else {
    ok = parse("--e1-Pa", o.e1_Pa, kModulusRange, e1) && ok;
    ok = parse("--nu1", o.nu1, kPoissonRange, nu1) && ok;
    ok = parse("--e2-Pa", o.e2_Pa, kModulusRange, e2) && ok;
    ok = parse("--nu2", o.nu2, kPoissonRange, nu2) && ok;
    if (ok) c.composite_modulus_Pa = models::composite_modulus_Pa(e1, nu1, e2, nu2);
  }
  if (!ok) return 2;
  if (!models::is_valid(c)) {  // unreachable with the ranges above; kept as a guard
    std::fprintf(stderr, "ringguard contact: invalid roughness/modulus parameters\n");
    return 2;
  }

  models::gt_tables_init();
  const double h_m = c.sigma_m == 0.0 ? 0.0 : lambda * c.sigma_m;  // no "-0" when smooth
  const double f1 = models::gt_f1_exact(lambda);
  const double f32 = models::gt_f32_exact(lambda);
  const double f2 = models::gt_f2_exact(lambda);
  const double f52 = models::gt_f52_exact(lambda);
  const models::GtValue f2_fast = models::gt_f2(lambda);
  const models::GtValue f52_fast = models::gt_f52(lambda);
  const double k_Pa = models::asperity_pressure_coefficient_Pa(c);
  const double p_exact_Pa = models::asperity_pressure_exact_Pa(c, h_m);
  const models::AsperityPressure p_fast = models::asperity_pressure(c, h_m);

  if (o.json) {
    std::printf(
        "{\"lambda\": %.17g, \"h_m\": %.17g, \"sigma_m\": %.17g, \"sigma_beta_eta\": %.17g, "
        "\"sigma_over_beta\": %.17g, \"composite_modulus_Pa\": %.17g, \"F1\": %.17g, "
        "\"F32\": %.17g, \"F2\": %.17g, \"F52\": %.17g, \"F2_fast\": %.17g, "
        "\"dF2_dlambda_fast\": %.17g, \"F52_fast\": %.17g, \"dF52_dlambda_fast\": %.17g, "
        "\"asperity_coefficient_Pa\": %.17g, \"asperity_pressure_Pa\": %.17g, "
        "\"asperity_pressure_fast_Pa\": %.17g, \"d_asperity_pressure_dh_Pa_per_m\": %.17g}\n",
        lambda, h_m, c.sigma_m, c.sigma_beta_eta, c.sigma_over_beta, c.composite_modulus_Pa, f1,
        f32, f2, f52, f2_fast.value, f2_fast.d_dlambda, f52_fast.value, f52_fast.d_dlambda, k_Pa,
        p_exact_Pa, p_fast.pressure_Pa, p_fast.d_dh_Pa_per_m);
    return 0;
  }
  std::printf("Greenwood–Tripp asperity contact at λ = h/σ = %g (h = %g µm)%s\n", lambda, h_m * 1e6,
              lambda < 0.0 ? " — negative clearance, unphysical" : "");
  std::printf("  σ = %g µm, σβη = %g, σ/β = %g, E' = %.6g GPa", c.sigma_m * 1e6, c.sigma_beta_eta,
              c.sigma_over_beta, c.composite_modulus_Pa * 1e-9);
  if (o.modulus_Pa.empty()) {
    std::printf(" (eq. 12: E1 %g GPa ν1 %g, E2 %g GPa ν2 %g)", e1 * 1e-9, nu1, e2 * 1e-9, nu2);
  } else {
    std::printf(" (given)");
  }
  std::printf("\n");
  std::printf("  %-7s %24s %24s %24s\n", "", "exact", "RT table", "dF/dλ (RT table)");
  std::printf("  %-7s %24.16e\n", "F_1", f1);
  std::printf("  %-7s %24.16e\n", "F_3/2", f32);
  std::printf("  %-7s %24.16e %24.16e %24.16e\n", "F_2", f2, f2_fast.value, f2_fast.d_dlambda);
  std::printf("  %-7s %24.16e %24.16e %24.16e\n", "F_5/2", f52, f52_fast.value, f52_fast.d_dlambda);
  if (c.sigma_m == 0.0) {
    std::printf("  σ = 0: smooth surfaces carry no asperity load, p_a = 0\n");
  } else {
    std::printf(
        "  p_a = K·F_5/2 = %.9g Pa exact, %.9g Pa RT table (K = %.9g Pa), dp_a/dh = %.6g "
        "Pa/m\n",
        p_exact_Pa, p_fast.pressure_Pa, k_Pa, p_fast.d_dh_Pa_per_m);
  }
  return 0;
}

}  // namespace

void add_contact(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<ContactOptions>();
  auto* cmd = app.add_subcommand(
      "contact",
      "Greenwood–Tripp asperity contact at clearance ratio λ = h/σ: F_2, F_5/2 (exact and the RT "
      "table), E' (eq. 12, no factor 2) and the asperity pressure p_a = (16√2π/15)(σβη)² E' "
      "√(σ/β) F_5/2(λ) (eq. 11). Defaults: σ = 0.2 µm, σβη = 0.04, σ/β = 1e-3, steel ring "
      "(210 GPa, ν 0.3) on sapphire (345 GPa, ν 0.27). Bad values exit with code 2.");
  cmd->add_option("--lambda", opts->lambda,
                  "clearance over composite roughness λ = h/σ (dimensionless), required; "
                  "-100 … 100 (λ < 0 is interpenetration, unphysical)")
      ->type_name("NUMBER");
  cmd->add_option("--sigma-m", opts->sigma_m,
                  "composite RMS roughness σ (m), 0 … 1e-4, 0 = smooth (no asperity load)")
      ->type_name("NUMBER")
      ->capture_default_str();
  cmd->add_option("--sigma-beta-eta", opts->sigma_beta_eta,
                  "σβη (dimensionless), 0 < σβη ≤ 1, typically 0.03–0.06")
      ->type_name("NUMBER")
      ->capture_default_str();
  cmd->add_option("--sigma-over-beta", opts->sigma_over_beta,
                  "σ/β (dimensionless), 0 < σ/β ≤ 1, typically 1e-4–1e-2")
      ->type_name("NUMBER")
      ->capture_default_str();
  cmd->add_option("--modulus-Pa", opts->modulus_Pa,
                  "composite modulus E' (Pa), 0 < E' ≤ 1e13; instead of the four material "
                  "options")
      ->type_name("NUMBER");
  auto flag_material = [opts](const std::string&) { opts->material_given = true; };
  cmd->add_option("--e1-Pa", opts->e1_Pa, "Young's modulus of the ring E1 (Pa), 0 < E ≤ 1e13")
      ->type_name("NUMBER")
      ->capture_default_str()
      ->each(flag_material);
  cmd->add_option("--nu1", opts->nu1, "Poisson's ratio of the ring ν1, -1 < ν ≤ 0.5")
      ->type_name("NUMBER")
      ->capture_default_str()
      ->each(flag_material);
  cmd->add_option("--e2-Pa", opts->e2_Pa, "Young's modulus of the bore E2 (Pa), 0 < E ≤ 1e13")
      ->type_name("NUMBER")
      ->capture_default_str()
      ->each(flag_material);
  cmd->add_option("--nu2", opts->nu2, "Poisson's ratio of the bore ν2, -1 < ν ≤ 0.5")
      ->type_name("NUMBER")
      ->capture_default_str()
      ->each(flag_material);
  cmd->add_flag("--json", opts->json, "print one JSON object instead of text");
  cmd->callback([opts, &exit_code] { exit_code = run(*opts); });
}

}  // namespace ringguard::cli
