#include "ringguard/offline/cycle_output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include "ringguard/offline/h5_writer.hpp"

namespace ringguard::offline {

namespace {
using Dims = std::vector<std::uint64_t>;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
}  // namespace

CycleSummary summarize(const CycleResult& r, const models::EngineConfig& cfg) {
  CycleSummary s;
  const int n = r.nodes, steps = r.steps;
  if (n <= 0 || steps <= 0 || r.h_min_m.size() != static_cast<std::size_t>(n) * steps) return s;
  // The minimum over converged steps: a non-converged step's films are the last Newton
  // iterate, reported in the file but not a result (all steps when none converged).
  bool any_converged = false;
  for (const std::uint8_t c : r.step_converged) any_converged = any_converged || c != 0;
  std::size_t q = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < r.h_min_m.size(); ++k) {
    const bool use = !any_converged || r.step_converged[k / static_cast<std::size_t>(n)] != 0;
    if (use && r.h_min_m[k] < best) {
      best = r.h_min_m[k];
      q = k;
    }
  }
  s.min_film_m = best;
  s.min_film_crank_deg = r.crank_deg[q / n];
  s.min_film_phi_deg = 360.0 * static_cast<double>(q % n) / n;
  {
    const std::size_t row = q / static_cast<std::size_t>(n) * static_cast<std::size_t>(n);
    const auto [lo, hi] =
        std::minmax_element(r.h_min_m.begin() + static_cast<std::ptrdiff_t>(row),
                            r.h_min_m.begin() + static_cast<std::ptrdiff_t>(row) + n);
    s.min_film_uniform = *hi - *lo <= 1e-6 * *lo;
  }
  const double arc = kTwoPi * 0.5 * cfg.geometry.bore_m / n;
  double sum = 0.0;
  for (int k = 0; k < steps; ++k) {
    double p = 0.0;
    for (int i = 0; i < n; ++i) {
      p += std::abs(r.friction_N_per_m[static_cast<std::size_t>(k) * n + i] *
                    r.ring_velocity_m_per_s[k]) *
           arc;
    }
    sum += p;
    s.peak_friction_power_W = std::max(s.peak_friction_power_W, p);
  }
  s.mean_friction_power_W = sum / steps;
  for (const std::uint8_t g : r.regime) {
    if (g >= 1 && g <= 5) s.regime_fraction[g - 1] += 1.0;
  }
  for (double& f : s.regime_fraction) f /= static_cast<double>(r.regime.size());
  const double dz = r.axial_nodes > 1 ? r.bore_z_m[1] - r.bore_z_m[0] : 0.0;
  for (const double w : r.bore_wear_m) {
    s.bore_wear_max_m = std::max(s.bore_wear_max_m, w);
    s.bore_wear_volume_m3 += w * dz * arc;
  }
  for (const double w : r.ring_wear_m) s.ring_wear_max_m = std::max(s.ring_wear_max_m, w);
  if (!r.mass.empty()) s.mass_residual_rel = r.mass.back().residual_rel;
  return s;
}

void write_cycle_h5(const std::string& path, const CycleResult& r, const models::EngineConfig& cfg,
                    const CycleFileInfo& info) {
  H5Writer w(path);
  const auto S = static_cast<std::uint64_t>(r.steps), N = static_cast<std::uint64_t>(r.nodes),
             M = static_cast<std::uint64_t>(r.axial_nodes),
             C = static_cast<std::uint64_t>(r.mass.size());
  w.attribute("/", "schema", "ringguard.cycle/1");
  w.attribute("/", "program", "ringguard cycle");
  w.attribute("/", "program_version", info.program_version);
  w.attribute("/", "config_name", cfg.name);
  w.attribute("/", "config_hash", info.config_hash);
  w.attribute("/", "config_file", info.config_file);
  w.attribute("/", "cycles_run", r.cycles_run);
  w.attribute("/", "repeated", r.repeated ? 1.0 : 0.0);
  w.attribute("/", "repeat_error", r.repeat_error);
  w.attribute("/", "crank_step_deg", r.crank_step_deg);
  w.attribute("/", "elastic_pressure_Pa", r.elastic_pressure_Pa);
  w.attribute("/", "nonconverged_steps", r.nonconverged_steps);
  w.attribute("/", "section_warnings", r.section_warnings);
  w.attribute("/", "bore_m", cfg.geometry.bore_m);
  w.attribute("/", "ring_axial_width_m", cfg.ring.axial_width_m);
  w.attribute("/", "wall_s", r.wall_s);
  const CycleSummary s = summarize(r, cfg);
  w.attribute("/", "min_film_m", s.min_film_m);
  w.attribute("/", "min_film_crank_deg", s.min_film_crank_deg);
  w.attribute("/", "min_film_phi_deg", s.min_film_phi_deg);
  w.attribute("/", "min_film_uniform", s.min_film_uniform ? 1.0 : 0.0);
  w.attribute("/", "mean_friction_power_W", s.mean_friction_power_W);

  const std::vector<double> speed(r.steps, cfg.operating.speed_rpm);
  w.dataset("/step/crank_deg", r.crank_deg, {S}, "deg", "crank angle, 0 = TDC intake");
  w.dataset("/step/time_s", r.time_s, {S}, "s", "time from the start of the cycle");
  w.dataset("/step/speed_rpm", speed, {S}, "rpm", "engine speed");
  w.dataset("/step/ring_velocity_m_per_s", r.ring_velocity_m_per_s, {S}, "m/s",
            "ring (piston) velocity, + down (away from the head)");
  w.dataset("/step/ring_z_m", r.ring_z_m, {S}, "m", "ring top edge below the bore top");
  w.dataset("/step/p_cylinder_Pa", r.p_cylinder_Pa, {S}, "Pa", "cylinder pressure, absolute");
  w.dataset("/step/p_back_Pa", r.p_back_Pa, {S}, "Pa", "ring back pressure, gauge");
  w.dataset("/step/p_below_Pa", r.p_below_Pa, {S}, "Pa", "pressure under the ring, gauge");
  w.dataset("/step/converged", r.step_converged, {S}, "1",
            "1 = the ring coupling met its tolerance at this step");
  const std::vector<std::int32_t> iters(r.step_iterations.begin(), r.step_iterations.end());
  w.dataset("/step/iterations", iters, {S}, "1", "coupling Newton iterations");

  w.dataset("/node/phi_rad", r.bore_phi_rad, {N}, "rad", "ring node angle from the thrust side");
  w.dataset("/film/h_min_m", r.h_min_m, {S, N}, "m", "minimum film thickness");
  w.dataset("/film/load_hydro_N_per_m", r.load_hydro_N_per_m, {S, N}, "N/m",
            "hydrodynamic load per unit circumference");
  w.dataset("/film/load_asperity_N_per_m", r.load_asperity_N_per_m, {S, N}, "N/m",
            "asperity (Greenwood-Tripp) load per unit circumference");
  w.dataset("/film/friction_N_per_m", r.friction_N_per_m, {S, N}, "N/m",
            "friction force per unit circumference on the ring, signed against the motion");
  w.dataset("/film/x1_over_b", r.x1_over_b, {S, N}, "1", "attachment point / ring width");
  w.dataset("/film/supply_m", r.supply_m, {S, N}, "m",
            "supplied film ahead of the ring (0 = fully flooded)");
  w.dataset("/film/film_left_m", r.film_left_m, {S, N}, "m", "film the ring leaves behind");
  w.dataset("/film/regime", r.regime, {S, N}, "1",
            "1 FF hydrodynamic, 2 PF hydrodynamic, 3 FF mixed, 4 PF mixed, 5 boundary");
  w.dataset("/film/status", r.status, {S, N}, "1",
            "section status: 0 converged, 1 max iterations, 2 out of table range, 3 invalid "
            "input, 4 no equilibrium, 5 detachment limit");

  w.dataset("/bore/phi_rad", r.bore_phi_rad, {N}, "rad", "bore grid angle from the thrust side");
  w.dataset("/bore/z_m", r.bore_z_m, {M}, "m", "bore grid cell centre below the bore top");
  w.dataset("/bore/temperature_K", r.bore_temperature_K, {N, M}, "K", "bore surface temperature");
  w.dataset("/bore/wear_m", r.bore_wear_m, {N, M}, "m", "bore wear depth over the last cycle");
  if (!r.bore_film_after_intake_m.empty()) {
    w.dataset("/bore/film_after_intake_m", r.bore_film_after_intake_m, {N, M}, "m",
              "bore oil film at BDC of intake (180 deg)");
  }
  if (!r.bore_film_after_power_m.empty()) {
    w.dataset("/bore/film_after_power_m", r.bore_film_after_power_m, {N, M}, "m",
              "bore oil film at BDC of expansion (540 deg)");
  }
  w.dataset("/bore/film_at_trr_m", r.bore_film_trr_m, {S, N}, "m",
            "bore oil film on the cell at top-ring reversal, vs crank angle");

  w.dataset("/ring/compliance_m_per_N_per_m",
            std::span<const double>(r.compliance_m_per_N_per_m.data(),
                                    static_cast<std::size_t>(r.compliance_m_per_N_per_m.size())),
            {N, N}, "m/(N/m)",
            "ring bending compliance C (modes n >= 2): radial displacement per radial load per "
            "unit circumference; symmetric");
  w.dataset("/ring/dry_fit_clearance_m", r.dry_fit_clearance_m, {N}, "m",
            "clearance of the dry ring (tension only) in the bore at top-ring reversal");
  w.dataset("/ring/wear_m", r.ring_wear_m, {N}, "m", "ring face wear depth over the last cycle");

  std::vector<double> dep, eva, pick, chg, res;
  for (const auto& m : r.mass) {
    dep.push_back(m.deposited_m3);
    eva.push_back(m.evaporated_m3);
    pick.push_back(m.picked_up_m3);
    chg.push_back(m.stored_change_m3);
    res.push_back(m.residual_rel);
  }
  w.dataset("/mass_balance/deposited_m3", dep, {C}, "m^3", "oil deposited on the bore, per cycle");
  w.dataset("/mass_balance/evaporated_m3", eva, {C}, "m^3", "oil evaporated, per cycle");
  w.dataset("/mass_balance/picked_up_m3", pick, {C}, "m^3", "oil picked up by the ring, per cycle");
  w.dataset("/mass_balance/stored_change_m3", chg, {C}, "m^3", "change of the bore's oil");
  w.dataset("/mass_balance/residual_rel", res, {C}, "1",
            "|change - (deposited - evaporated - picked up)| / deposited");
  w.close();
}

}  // namespace ringguard::offline
