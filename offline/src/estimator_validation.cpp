#include "ringguard/offline/estimator_validation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "ringguard/models/cylinder_pressure.hpp"
#include "ringguard/models/kinematics.hpp"
#include "ringguard/offline/cycle.hpp"

namespace ringguard::offline {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;

double rel(double est, double ref) {
  const double d = std::abs(ref);
  return d > 0.0 ? std::abs(est - ref) / d : (est == 0.0 ? 0.0 : 1.0);
}

bool near_dead_centre(double crank_deg, double window_deg) {
  const double th = std::fmod(std::fmod(crank_deg, 180.0) + 180.0, 180.0);
  return th <= window_deg || th >= 180.0 - window_deg;
}
}  // namespace

models::EngineConfig apply(const models::EngineConfig& base, const HeldOutPoint& p) {
  models::EngineConfig c = base;
  c.operating.speed_rpm = p.speed_rpm;
  c.operating.intake_pressure_Pa = p.intake_pressure_Pa;
  for (double& t : c.bore.temperature_axial_K.y) t += p.bore_temperature_shift_K;
  for (double& t : c.bore.temperature_map_K.value) t += p.bore_temperature_shift_K;
  if (p.supply_constant_m > 0.0) {
    c.operating.supply = models::SupplyMode::kConstant;
    c.operating.supply_constant_m = p.supply_constant_m;
  }
  c.bore.hot_spots.insert(c.bore.hot_spots.end(), p.hot_spots.begin(), p.hot_spots.end());
  return c;
}

ErrorStats error_stats(std::vector<double>& e) {
  ErrorStats s;
  s.count = e.size();
  if (e.empty()) return s;
  std::sort(e.begin(), e.end());
  auto q = [&](double f) {
    const double x = f * static_cast<double>(e.size() - 1);
    const std::size_t i = static_cast<std::size_t>(x);
    const double w = x - static_cast<double>(i);
    return i + 1 < e.size() ? e[i] * (1.0 - w) + e[i + 1] * w : e[i];
  };
  s.median = q(0.5);
  s.p95 = q(0.95);
  s.max = e.back();
  return s;
}

ValidationReport validate_estimator(
    const models::EngineConfig& base, const std::vector<HeldOutPoint>& points,
    const ValidationSettings& settings, const models::RingTables* tables,
    const std::function<void(const ValidationProgress&)>& progress) {
  using Clock = std::chrono::steady_clock;
  ValidationReport report;
  models::RingTables own;
  if (tables == nullptr) {
    own = generate_ring_tables(base, settings.grid, {}, 0, &report.tables);
    tables = &own;
  }
  report.table_bytes = tables->bytes();
  const models::RingTablesView tv = tables->view();
  std::vector<double> all_h, all_dc;

  for (std::size_t pi = 0; pi < points.size(); ++pi) {
    const HeldOutPoint& point = points[pi];
    const models::EngineConfig cfg = apply(base, point);
    PointValidation pv;
    pv.label = point.label;
    const auto t0 = Clock::now();
    const CycleResult full = run_cycles(cfg, [&](const CycleProgress& p) {
      if (progress) progress({pi, points.size(), p.cycle, p.max_cycles, p.step, p.steps});
    });
    pv.full_solve_s = std::chrono::duration<double>(Clock::now() - t0).count();
    pv.cycles = full.cycles_run;
    pv.full_not_converged = full.nonconverged_steps;

    const models::RingEstimatorData data = make_ring_estimator_data(cfg);
    const models::RingEstimatorModel model(tv, data.view(), settings.estimator);
    if (!model.ok()) throw std::invalid_argument(model.error());
    models::RingEstimator est(model);
    const int n = data.geometry.nodes;
    const int m = data.geometry.bore_axial_nodes;
    const double b = data.geometry.ring_width_m;
    const double dz = (data.geometry.bore_z_bottom_m - data.geometry.bore_z_top_m) / m;
    std::vector<double> bore_t(static_cast<std::size_t>(n) * m), film_t(n), supply;
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < m; ++k) {
        bore_t[static_cast<std::size_t>(i) * m + k] =
            cfg.bore.temperature_K(kTwoPi * i / n, data.geometry.bore_z_top_m + (k + 0.5) * dz);
      }
    }
    if (!est.set_bore_temperature(bore_t)) {
      throw std::runtime_error("validate_estimator: bore temperature field rejected");
    }
    const auto& op = cfg.operating;
    if (op.supply == models::SupplyMode::kFlooded) {
      supply.assign(n, std::numeric_limits<double>::infinity());
    } else if (op.supply == models::SupplyMode::kConstant) {
      supply.assign(n, op.supply_constant_m);
    } else if (op.supply == models::SupplyMode::kMap) {
      supply.assign(n, 0.0);
    }
    const int steps = full.steps;
    const int sub = std::max(settings.substeps, 1);
    const double dtheta = 720.0 / steps;
    const double dt = dtheta / (6.0 * op.speed_rpm) / sub;
    const std::size_t sn = static_cast<std::size_t>(steps) * n;
    std::vector<double> h(sn), fric(sn), fasp(sn), sup(sn), left(sn), power(steps);
    std::vector<std::uint8_t> regime(sn);
    const models::CrankGeometry g = data.geometry.crank;
    const double omega = models::rpm_to_rad_per_s(op.speed_rpm);
    double est_s = 0.0;
    long est_steps = 0;
    for (int cycle = 1; cycle <= full.cycles_run; ++cycle) {
      if (progress) progress({pi, points.size(), 0, full.cycles_run, cycle - 1, full.cycles_run});
      est.reset_wear();
      pv.estimator_not_converged = 0;
      for (int s = 0; s < steps; ++s) {
        for (int j = 1; j <= sub; ++j) {
          // Sub-steps end on the full solve's angle s·Δθ, where the outputs are compared.
          const double th = s * dtheta - static_cast<double>(sub - j) * dtheta / sub;
          const double p_cyl = models::modelled_cylinder_pressure_Pa(cfg, th);
          const double p_back = models::ring_back_pressure_Pa(op, p_cyl, th);
          const auto pm = models::piston_motion(g, th, omega);
          const double z = data.geometry.top_ring_tdc_z_m + pm.position_m;
          for (int i = 0; i < n; ++i) {
            film_t[i] = cfg.bore.temperature_K(kTwoPi * i / n, z + 0.5 * b);
            if (op.supply == models::SupplyMode::kMap) {
              supply[i] = op.supply_map_m.at(kTwoPi * i / n, z);
            }
          }
          models::RingEstimatorInputs in;
          in.time_step_s = dt;
          in.crank_deg = th;
          in.speed_rpm = op.speed_rpm;
          in.cylinder_pressure_Pa = p_cyl;
          in.back_pressure_Pa = p_back;
          in.film_temperature_K = film_t;
          in.supplied_film_m = supply;
          const auto ts = Clock::now();
          const models::EstimatorStatus st = est.step(in);
          est_s += std::chrono::duration<double>(Clock::now() - ts).count();
          ++est_steps;
          pv.evaluations_per_step += est.local_evaluations();
          pv.coupling_iterations_per_step += est.coupling_iterations();
          if (st == models::EstimatorStatus::kInvalidInput) {
            throw std::runtime_error("validate_estimator: estimator rejected its inputs");
          }
          if (st == models::EstimatorStatus::kNotConverged && j == sub)
            ++pv.estimator_not_converged;
        }
        const auto hh = est.h_min_m();
        const auto ff = est.friction_N_per_m();
        const auto fa = est.load_asperity_N_per_m();
        const auto rg = est.regime();
        const auto su = est.supply_m();
        const auto fl = est.film_left_m();
        power[s] = 0.0;
        for (int i = 0; i < n; ++i) {
          const std::size_t q = static_cast<std::size_t>(s) * n + i;
          h[q] = hh[i];
          fric[q] = ff[i];
          fasp[q] = fa[i];
          sup[q] = su[i];
          left[q] = fl[i];
          regime[q] = static_cast<std::uint8_t>(rg[i]);
        }
      }
    }
    pv.estimator_s = est_s;
    pv.estimator_step_us = est_steps > 0 ? 1e6 * est_s / static_cast<double>(est_steps) : 0.0;
    pv.evaluations_per_step /= static_cast<double>(std::max<long>(est_steps, 1));
    pv.coupling_iterations_per_step /= static_cast<double>(std::max<long>(est_steps, 1));

    // Comparison over the last cycle.
    std::vector<double> eh, edc, ef, eun, esu, efl;
    double f_est = 0.0, f_full = 0.0, p_est = 0.0, p_full = 0.0, a_est = 0.0, a_full = 0.0;
    std::size_t agree = 0;
    std::vector<double> ring_f_est(steps, 0.0), ring_f_full(steps, 0.0);
    for (int s = 0; s < steps; ++s) {
      const bool dc = near_dead_centre(full.crank_deg[s], settings.dead_centre_window_deg);
      const double u = std::abs(full.ring_velocity_m_per_s[s]);
      for (int i = 0; i < n; ++i) {
        const std::size_t q = static_cast<std::size_t>(s) * n + i;
        const double e = rel(h[q], full.h_min_m[q]);
        (full.step_converged[s] == 0 ? eun : dc ? edc : eh).push_back(e);
        const double s_full = full.supply_m[q];
        if (!dc && full.ring_velocity_m_per_s[s] < 0.0 && std::isfinite(s_full) && s_full > 1e-9) {
          esu.push_back(rel(sup[q], s_full));
        }
        const double l_full = full.film_left_m[q];
        if (!dc && full.ring_velocity_m_per_s[s] > 0.0 && std::isfinite(l_full) && l_full > 1e-9) {
          efl.push_back(rel(left[q], l_full));
        }
        ring_f_est[s] += fric[q];
        ring_f_full[s] += full.friction_N_per_m[q];
        a_est += fasp[q];
        a_full += full.load_asperity_N_per_m[q];
        agree += regime[q] == full.regime[q] ? 1 : 0;
      }
      f_est += ring_f_est[s];
      f_full += ring_f_full[s];
      p_est += ring_f_est[s] * u;
      p_full += ring_f_full[s] * u;
    }
    pv.crank_deg = full.crank_deg;
    pv.friction_full_N = ring_f_full;
    pv.friction_est_N = ring_f_est;
    pv.h_node0_full_m.resize(steps);
    pv.h_node0_est_m.resize(steps);
    pv.asperity_full_N.assign(steps, 0.0);
    pv.asperity_est_N.assign(steps, 0.0);
    for (int s = 0; s < steps; ++s) {
      const std::size_t q0 = static_cast<std::size_t>(s) * n;
      pv.h_node0_full_m[s] = full.h_min_m[q0];
      pv.h_node0_est_m[s] = h[q0];
      for (int i = 0; i < n; ++i) {
        pv.asperity_full_N[s] += full.load_asperity_N_per_m[q0 + i];
        pv.asperity_est_N[s] += fasp[q0 + i];
      }
    }
    const double f_scale = f_full / steps;
    for (int s = 0; s < steps; ++s) {
      if (!near_dead_centre(full.crank_deg[s], settings.dead_centre_window_deg)) {
        ef.push_back(std::abs(ring_f_est[s] - ring_f_full[s]) / f_scale);
      }
    }
    all_h.insert(all_h.end(), eh.begin(), eh.end());
    all_dc.insert(all_dc.end(), edc.begin(), edc.end());
    pv.h_min = error_stats(eh);
    pv.h_min_dead_centres = error_stats(edc);
    pv.h_min_reference_unconverged = error_stats(eun);
    pv.friction_step = error_stats(ef);
    pv.supply = error_stats(esu);
    pv.film_left = error_stats(efl);
    pv.friction_mean_rel = rel(f_est, f_full);
    pv.friction_power_mean_rel = rel(p_est, p_full);
    pv.asperity_mean_rel = rel(a_est, a_full);
    pv.regime_agreement = static_cast<double>(agree) / static_cast<double>(sn);
    double w_est = 0.0, w_full = 0.0, r_est = 0.0, r_full = 0.0;
    for (const double w : est.bore_wear_m()) w_est += w;
    for (const double w : full.bore_wear_m) w_full += w;
    for (const double w : est.ring_wear_m()) r_est += w;
    for (const double w : full.ring_wear_m) r_full += w;
    pv.wear_cycle_rel = rel(w_est, w_full);
    pv.ring_wear_cycle_rel = rel(r_est, r_full);
    report.points.push_back(pv);
  }
  report.h_min_all = error_stats(all_h);
  report.h_min_dead_centres_all = error_stats(all_dc);
  return report;
}

}  // namespace ringguard::offline
