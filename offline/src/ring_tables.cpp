#include "ringguard/offline/ring_tables.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <string>

#include "ringguard/models/evaporation.hpp"
#include "ringguard/models/kinematics.hpp"
#include "ringguard/models/lubricant.hpp"
#include "ringguard/models/ring_section.hpp"
#include "ringguard/offline/cycle.hpp"
#include "ringguard/offline/ring_fe.hpp"

namespace ringguard::offline {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kRefLoad_N_per_m = 1000.0;  // N of a generated node (any value: homogeneity)
constexpr double kRefViscosity_Pa_s = 0.01;  // μ of a generated node (any value)
constexpr double kMinSlidingShare = 1e-6;    // a/N floor: nodes hold the U → 0⁺ limit
constexpr double kMinAttachedEta = 1e-4;     // η = 0 node just above the detachment limit

// min over x₁ ∈ [0, b) of the inlet flux q(x₁) of the film h (the flux balance of eq. 22 has a
// root, i.e. a film attaches, exactly when U·h̄ ≥ this; ring_section.hpp): 48 samples, then a
// golden-section refinement around the smallest.
double min_inlet_flux(models::RingSectionSolver& solver, const models::SectionInputs& in,
                      double h) {
  const double b = in.profile.width_m();
  const double x_end = b * (1.0 - 1e-6);
  constexpr int kSamples = 48;
  auto q = [&](double x1) {
    models::FilmEvaluation e;
    return solver.evaluate(in, h, std::clamp(x1, 0.0, x_end), e)
               ? e.inlet_flux_m2_per_s
               : std::numeric_limits<double>::infinity();
  };
  int best = 0;
  double q_best = q(0.0);
  for (int k = 1; k <= kSamples; ++k) {
    const double v = q(x_end * k / kSamples);
    if (v < q_best) {
      q_best = v;
      best = k;
    }
  }
  double lo = x_end * std::max(best - 1, 0) / kSamples,
         hi = x_end * std::min(best + 1, kSamples) / kSamples;
  constexpr double kGolden = 0.6180339887498949;
  double x1 = hi - kGolden * (hi - lo), x2 = lo + kGolden * (hi - lo);
  double f1 = q(x1), f2 = q(x2);
  for (int it = 0; it < 30; ++it) {
    if (f1 < f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - kGolden * (hi - lo);
      f1 = q(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + kGolden * (hi - lo);
      f2 = q(x2);
    }
  }
  return std::min({q_best, f1, f2});
}

void check_config(const models::EngineConfig& cfg) {
  const auto issues = models::validate(cfg);
  if (!issues.empty()) {
    std::string msg = "invalid engine configuration:";
    for (const auto& is : issues) {
      msg += "\n  " + is.key + " = " + is.value + " (accepted: " + is.accepted + ")";
    }
    throw std::invalid_argument(msg);
  }
  if (!cfg.operating.piston_tilt_rad.empty()) {
    throw std::invalid_argument(
        "operating.piston_tilt_rad: the ring tables assume an untilted face (tilt rotates the "
        "profile per node); remove the tilt table or extend the tables by a tilt axis");
  }
  if (!(cfg.bore.sigma_m > 0.0)) {
    throw std::invalid_argument("bore.sigma_m = 0: the ring tables need a rough surface (σ > 0)");
  }
}

models::FaceProfile profile(const models::EngineConfig& cfg) {
  const auto& ring = cfg.ring;
  return ring.profile_drop_m.empty()
             ? models::FaceProfile::barrel(ring.axial_width_m, ring.crown_height_m,
                                           ring.crown_offset_m, 0.0)
             : models::FaceProfile::table(ring.axial_width_m, ring.profile_drop_m.data(),
                                          static_cast<int>(ring.profile_drop_m.size()), 0.0);
}

// α = 4δ_eff/b² of the load scales, δ_eff = max(largest face drop, 10σ) (ring_tables.hpp).
double curvature_per_m(const models::EngineConfig& cfg) {
  const models::FaceProfile p = profile(cfg);
  const double b = cfg.ring.axial_width_m;
  double drop = 0.0;
  for (int i = 0; i <= 100; ++i) drop = std::max(drop, p.drop_m(b * i / 100.0));
  return 4.0 * std::max(drop, 10.0 * cfg.bore.sigma_m) / (b * b);
}
}  // namespace

models::SectionInputs section_inputs(const models::EngineConfig& cfg) {
  const auto& ring = cfg.ring;
  const auto& bore = cfg.bore;
  models::SectionInputs in;
  in.profile = profile(cfg);
  in.contact = {bore.sigma_m, bore.sigma_beta_eta, bore.sigma_over_beta,
                models::composite_modulus_Pa(ring.youngs_modulus_Pa, ring.poisson_ratio,
                                             bore.youngs_modulus_Pa, bore.poisson_ratio)};
  in.boundary_friction_coefficient = bore.boundary_friction;
  in.boundary = cfg.numerics.boundary == "reynolds" ? models::PressureBoundary::kReynolds
                                                    : models::PressureBoundary::kHalfSommerfeld;
  in.nodes = cfg.numerics.nodes_across;
  in.tolerance = cfg.numerics.tolerance;
  in.ring_wear = ring.wear;
  in.bore_wear = bore.wear;
  in.squeeze = models::SqueezeMode::kExplicit;
  in.warm_start = false;
  return in;
}

models::RingTables generate_ring_tables(
    const models::EngineConfig& cfg, const RingTableGrid& grid,
    const std::function<void(const RingTableProgress&)>& progress, int threads,
    RingTableReport* report) {
  check_config(cfg);
  if (grid.film_nodes < 2 || grid.supply_nodes < 2 || grid.gas_intervals < 1 ||
      grid.squeeze_intervals < 1 || grid.asperity_nodes < 2 ||
      !(grid.film_log_max > grid.film_log_min) ||
      !(grid.temperature_max_K > grid.temperature_min_K) || !(grid.temperature_step_K > 0.0)) {
    throw std::invalid_argument(
        "ring table grid: node counts ≥ 2 (intervals ≥ 1), ranges "
        "increasing, temperature step > 0");
  }
  const auto t_start = std::chrono::steady_clock::now();
  models::gt_tables_init();
  const models::SectionInputs base = section_inputs(cfg);
  const double sigma = cfg.bore.sigma_m;
  const double b = cfg.ring.axial_width_m;
  const double alpha = curvature_per_m(cfg);
  const double factor = cfg.operating.below_ring_factor;

  models::RingTables t;
  t.sigma_m = sigma;
  t.width_m = b;
  t.curvature_per_m = alpha;
  t.below_ring_factor = factor;
  t.boundary_friction = cfg.bore.boundary_friction;
  t.regime_share = base.regime_share;
  for (auto* f : {&t.upstroke, &t.downstroke}) {
    f->film = models::uniform_nodes(grid.film_log_min, grid.film_log_max, grid.film_nodes);
    f->gas = models::cubic_nodes(grid.gas_intervals);
    f->squeeze = models::signed_cubic_nodes(grid.squeeze_intervals);
  }
  t.upstroke.supply = models::uniform_nodes(0.0, 1.0, grid.supply_nodes);
  t.downstroke.supply = {1.0};  // the cycle solve floods every downstroke
  const std::size_t nx = t.upstroke.film.size(), ng = t.upstroke.gas.size(),
                    ns = t.upstroke.squeeze.size(), nr = t.upstroke.supply.size();
  const std::size_t n_up = nx * nr * ng * ns, n_down = nx * ng * ns;
  t.upstroke.values.assign(n_up * models::kFaceQuantities, 0.0F);
  t.downstroke.values.assign(n_down * models::kFaceQuantities, 0.0F);

  t.upstroke.inlet.assign(nx * ng * ns, 0.0);
  t.downstroke.inlet.assign(nx * ng * ns, 0.0);
  t.upstroke.detach.assign(nx * ng * ns, 0.0);
  t.downstroke.detach.assign(nx * ng * ns, 0.0);
  const std::size_t total = n_up + n_down;
  const std::size_t columns = 2 * nx * ng * ns;  // (face, X, G, Ŝ): one flooded solve + ψ nodes
  std::atomic<std::size_t> done{0}, warnings{0}, failures{0};
  std::mutex progress_mutex;
  const std::size_t report_every = std::max<std::size_t>(total / 200, 1);

  auto solve_range = [&](const tbb::blocked_range<std::size_t>& range) {
    auto solver = std::make_unique<models::RingSectionSolver>();
    auto out = std::make_unique<models::SectionResult>();
    models::SectionInputs in = base;
    std::size_t local_warn = 0, local_fail = 0, local_done = 0;
    for (std::size_t col = range.begin(); col != range.end(); ++col) {
      const bool up = col < nx * ng * ns;
      std::size_t rem = up ? col : col - nx * ng * ns;
      const std::size_t is = rem % ns;
      rem /= ns;
      const std::size_t ig = rem % ng;
      const std::size_t ix = rem / ng;
      models::RingTables::Face& face = up ? t.upstroke : t.downstroke;
      const std::size_t npsi = face.supply.size();
      const double h = sigma * (1.0 + std::exp(face.film[ix]));
      // Source shares: gas G, squeeze Ŝ(1 − G), sliding (1 − G)(1 − |Ŝ|).
      double g_share = face.gas[ig];
      double c_share = face.squeeze[is] * (1.0 - g_share);
      double u_share = (1.0 - g_share) * (1.0 - std::abs(face.squeeze[is]));
      if (u_share < kMinSlidingShare) {
        const double scale = (1.0 - kMinSlidingShare) / (g_share + std::abs(c_share));
        g_share *= scale;
        c_share *= scale;
        u_share = kMinSlidingShare;
      }
      const double n_src = kRefLoad_N_per_m;
      const double mu = kRefViscosity_Pa_s;
      const double ah = alpha * h;
      const double speed = u_share * n_src * ah / mu;                 // a = μU/(αh)
      const double hdot = c_share * n_src * ah * std::sqrt(ah) / mu;  // c = μḣ/(αh)^{3/2}
      const double p_top = g_share * n_src / b;                       // g = p_top·b
      in.ring_velocity_m_per_s = up ? -speed : speed;
      in.viscosity_Pa_s = mu;
      in.pressure_top_Pa = p_top;
      in.pressure_bottom_Pa = factor * p_top;
      in.squeeze = models::SqueezeMode::kExplicit;
      in.squeeze_rate_m_per_s = hdot;
      double q_fl = 0.0, psi_det = 0.0;
      // η from 1 (flooded, solved first: it gives q_fl, then ψ_det) down to 0.
      for (std::size_t k = npsi; k-- > 0;) {
        const double eta = std::max(face.supply[k], kMinAttachedEta);
        const double psi = psi_det + eta * (1.0 - psi_det);
        const bool flooded = !up || k + 1 == npsi || !(q_fl > 0.0);
        in.supplied_film_m = flooded ? 0.0 : std::max(psi * q_fl / speed, 1e-12);
        const std::size_t node = ((ix * npsi + k) * ng + ig) * ns + is;
        float* v = face.values.data() + node * models::kFaceQuantities;
        if (flooded && k + 1 < npsi) {  // the flooded film needs no oil: every ψ is flooded
          const float* f =
              face.values.data() + (node + (npsi - 1 - k) * ng * ns) * models::kFaceQuantities;
          std::copy(f, f + models::kFaceQuantities, v);
          continue;
        }
        const models::SectionStatus st = solver->solve_film(in, h, *out);
        if (st != models::SectionStatus::kConverged) ++local_warn;
        if (k + 1 == npsi) {
          q_fl = out->inlet_flux_m2_per_s;
          const std::size_t column = (ix * ng + ig) * ns + is;
          face.inlet[column] = mu * q_fl / (n_src * h);
          if (up && q_fl > 0.0 && npsi > 1) {
            psi_det = std::clamp(min_inlet_flux(*solver, in, h) / q_fl, 0.0, 1.0 - 1e-6);
          }
          face.detach[column] = psi_det;
        }
        v[models::kLoad] = static_cast<float>(out->load_hydro_N_per_m / n_src);
        v[models::kFriction] = static_cast<float>(out->friction_viscous_N_per_m / n_src);
        v[models::kAttach] = static_cast<float>(out->x1_over_b);
        v[models::kFilmLeft] = static_cast<float>(out->film_left_m * u_share / h);  // ·a/(N·h)
        for (int q = 0; q < models::kFaceQuantities; ++q) {
          if (!std::isfinite(v[q])) ++local_fail;
        }
      }
      local_done += npsi;
    }
    warnings += local_warn;
    failures += local_fail;
    const std::size_t before = done.fetch_add(local_done);
    if (progress && (before + local_done) / report_every != before / report_every) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      progress({done.load(), total});
    }
  };
  const tbb::blocked_range<std::size_t> all(0, columns, 16);
  if (threads > 0) {
    tbb::task_arena arena(threads);
    arena.execute([&] { tbb::parallel_for(all, solve_range); });
  } else {
    tbb::parallel_for(all, solve_range);
  }
  if (failures.load() > 0) {
    throw std::runtime_error("ring tables: " + std::to_string(failures.load()) +
                             " non-finite values from section solves");
  }

  // Asperity load (eq. 14 with the section's quadrature), ln F_a on λ = (j + 1)/32.
  {
    models::RingSectionSolver solver;
    models::SectionInputs in = base;
    in.ring_velocity_m_per_s = -1.0;
    in.viscosity_Pa_s = kRefViscosity_Pa_s;
    t.asperity_dlambda = 8.0 / grid.asperity_nodes;
    t.asperity_lambda0 = t.asperity_dlambda;
    t.asperity_ln_N_per_m.resize(grid.asperity_nodes);
    for (int j = 0; j < grid.asperity_nodes; ++j) {
      models::FilmEvaluation e;
      const double lambda = t.asperity_lambda0 + j * t.asperity_dlambda;
      if (!solver.evaluate(in, lambda * sigma, 0.0, e)) {
        throw std::runtime_error("ring tables: asperity evaluation failed at λ = " +
                                 std::to_string(lambda));
      }
      t.asperity_ln_N_per_m[j] = std::log(std::max(e.load_asperity_N_per_m, 1e-300));
    }
  }
  // Viscosity and evaporation rate against temperature.
  const int nt = static_cast<int>(std::floor((grid.temperature_max_K - grid.temperature_min_K) /
                                             grid.temperature_step_K)) +
                 1;
  t.viscosity_T0_K = t.evaporation_T0_K = grid.temperature_min_K;
  t.viscosity_dT_K = t.evaporation_dT_K = grid.temperature_step_K;
  t.viscosity_ln_Pa_s.resize(nt);
  t.evaporation_ln_m_per_s.resize(nt);
  const models::Antoine antoine = models::antoine_constants(cfg.oil.species);
  const auto& bore = cfg.bore;
  const double h_d =
      models::mass_transfer_coefficient_m_per_s({bore.gas_htc_W_per_m2K, bore.gas_density_kg_per_m3,
                                                 bore.gas_cp_J_per_kgK, bore.gas_lewis_number});
  for (int k = 0; k < nt; ++k) {
    const double temp = grid.temperature_min_K + k * grid.temperature_step_K;
    const double mu = models::viscosity(cfg.oil.lubricant, temp).dynamic_Pa_s;
    const double rate =
        models::evaporation_rate(antoine, h_d, temp, cfg.oil.lubricant.density_kg_per_m3)
            .film_rate_m_per_s;
    if (!(mu > 0.0) || !std::isfinite(mu) || !std::isfinite(rate)) {
      throw std::invalid_argument("ring tables: viscosity or evaporation undefined at T = " +
                                  std::to_string(temp) + " K (grid.temperature_min_K … max_K)");
    }
    t.viscosity_ln_Pa_s[k] = std::log(mu);
    t.evaporation_ln_m_per_s[k] = std::log(std::max(rate, 1e-300));
  }
  if (report != nullptr) {
    report->solves = total;
    report->warnings = warnings.load();
    report->wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  }
  return t;
}

models::RingEstimatorData make_ring_estimator_data(const models::EngineConfig& cfg) {
  check_config(cfg);
  const auto& geo = cfg.geometry;
  const auto& ring = cfg.ring;
  const int n = cfg.numerics.nodes_around;
  const double b = ring.axial_width_m;
  const models::CrankGeometry crank{0.5 * geo.stroke_m, geo.conrod_m, geo.pin_offset_m};
  // The ring exactly as the cycle solve models it (cycle.hpp configured_ring()).
  const ConfiguredRing cr = configured_ring(cfg);
  const RingFe& fe = cr.fe;
  const double p_e = cr.elastic_pressure_Pa;
  const Eigen::MatrixXd& cmat = cr.bending_compliance_m_per_N_per_m;

  models::RingEstimatorData d;
  auto& g = d.geometry;
  g.nodes = n;
  g.crank = crank;
  g.top_ring_tdc_z_m = geo.top_ring_tdc_z_m;
  g.ring_width_m = b;
  g.elastic_pressure_Pa = p_e;
  g.ambient_pressure_Pa = cfg.operating.ambient_pressure_Pa;
  g.bore_axial_nodes = cfg.numerics.bore_axial_nodes;
  g.bore_z_top_m = geo.top_ring_tdc_z_m;
  g.bore_z_bottom_m = geo.top_ring_tdc_z_m + models::stroke_m(crank) + b;
  g.bore_m = geo.bore_m;
  g.ring_wear = ring.wear;
  g.bore_wear = cfg.bore.wear;
  d.compliance_m_per_N_per_m.resize(static_cast<std::size_t>(n) * n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j)
      d.compliance_m_per_N_per_m[static_cast<std::size_t>(i) * n + j] = cmat(i, j);
  }
  Eigen::VectorXd dv(n);
  for (int i = 0; i < n; ++i) {
    dv[i] = cfg.bore.distortion_m(kTwoPi * i / n, geo.top_ring_tdc_z_m + 0.5 * b);
  }
  const auto fit = fe.dry_fit(dv, p_e, 0.0);
  d.dry_fit_clearance_m.assign(fit.clearance_m.data(), fit.clearance_m.data() + n);
  const int m = g.bore_axial_nodes;
  const double dz = (g.bore_z_bottom_m - g.bore_z_top_m) / m;
  bool any = false;
  std::vector<double> dist(static_cast<std::size_t>(n) * m);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < m; ++k) {
      const double v = cfg.bore.distortion_m(kTwoPi * i / n, g.bore_z_top_m + (k + 0.5) * dz);
      dist[static_cast<std::size_t>(i) * m + k] = v;
      any = any || v != 0.0;
    }
  }
  if (any) d.distortion_m = std::move(dist);
  return d;
}

}  // namespace ringguard::offline
