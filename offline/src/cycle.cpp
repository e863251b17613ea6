#include "ringguard/offline/cycle.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

#include "ringguard/models/bore_film.hpp"
#include "ringguard/models/cylinder_pressure.hpp"
#include "ringguard/models/evaporation.hpp"
#include "ringguard/models/kinematics.hpp"
#include "ringguard/models/ring_section.hpp"
#include "ringguard/offline/ring_fe.hpp"

namespace ringguard::offline {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr int kMaxCouplingIterations = 40;
constexpr int kMaxLineSearch = 4;
constexpr int kMaxStalledIterations = 2;
constexpr double kInfMerit = 1e300;
constexpr double kStiffnessFloor = 1e-3;  // × F_R/h: a lifted-off node's pseudo-stiffness

models::CrankGeometry crank(const models::EngineConfig& c) {
  return {0.5 * c.geometry.stroke_m, c.geometry.conrod_m, c.geometry.pin_offset_m};
}

// Removes the n = 0 and n = 1 Fourier content of nodal vectors on the uniform ring grid:
// those modes are the free mean radius and translation, not bending.
Eigen::MatrixXd bending_projector(int n) {
  Eigen::MatrixXd p = Eigen::MatrixXd::Identity(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double a = kTwoPi * i / n, b = kTwoPi * j / n;
      p(i, j) -= (1.0 + 2.0 * (std::cos(a) * std::cos(b) + std::sin(a) * std::sin(b))) / n;
    }
  }
  return p;
}
}  // namespace

ConfiguredRing configured_ring(const models::EngineConfig& cfg) {
  const auto& geo = cfg.geometry;
  const auto& ring = cfg.ring;
  const int n = cfg.numerics.nodes_around;
  const double b = ring.axial_width_m;
  const RingSection sec = RingSection::for_bore(geo.bore_m, b, ring.radial_thickness_m,
                                                ring.youngs_modulus_Pa, ring.poisson_ratio);
  RingFeOptions fe_options;
  fe_options.topology = ring.topology == models::RingTopology::kClosed
                            ? RingTopology::kClosed
                            : RingTopology::kSplitAtAntiThrust;
  const RingFe fe(sec, n, fe_options);
  double p_e = ring.elastic_pressure_Pa;
  if (!(p_e > 0.0)) {
    p_e = ring.tangential_tension_N > 0.0
              ? RingFe::elastic_pressure_from_tension(ring.tangential_tension_N, b, geo.bore_m)
              : RingFe::elastic_pressure_from_free_gap(ring.free_gap_m, sec, geo.bore_m);
  }
  const Eigen::MatrixXd proj = bending_projector(n);
  Eigen::MatrixXd cmat = proj * fe.compliance() * proj;
  return ConfiguredRing{fe, p_e, std::move(cmat)};
}

CycleResult run_cycles(const models::EngineConfig& cfg,
                       const std::function<void(const CycleProgress&)>& progress) {
  {
    const auto issues = models::validate(cfg);
    if (!issues.empty()) {
      throw std::invalid_argument(models::issues_text(issues));
    }
  }
  using Clock = std::chrono::steady_clock;
  const auto t_start = Clock::now();
  double sections_s = 0.0, coupling_s = 0.0;

  const auto& geo = cfg.geometry;
  const auto& ring = cfg.ring;
  const auto& bore = cfg.bore;
  const auto& op = cfg.operating;
  const auto& num = cfg.numerics;
  const int n = num.nodes_around;
  const int steps = static_cast<int>(std::lround(720.0 / num.crank_step_deg));
  const double dtheta = 720.0 / steps;
  const double dt = dtheta / (6.0 * op.speed_rpm);
  const double omega = models::rpm_to_rad_per_s(op.speed_rpm);
  const double b = ring.axial_width_m;
  const auto g = crank(cfg);
  const double stroke = models::stroke_m(g);

  // Ring: FE compliance (bending only) and the elastic pressure of its tension.
  const ConfiguredRing cr = configured_ring(cfg);
  const RingFe& fe = cr.fe;
  const double p_e = cr.elastic_pressure_Pa;
  const Eigen::MatrixXd& cmat = cr.bending_compliance_m_per_N_per_m;

  CycleResult res;
  res.nodes = n;
  res.steps = steps;
  res.crank_step_deg = dtheta;
  res.elastic_pressure_Pa = p_e;
  res.compliance_m_per_N_per_m = cmat;

  std::vector<double> phi(n), cs(n), sn(n);
  for (int i = 0; i < n; ++i) {
    phi[i] = kTwoPi * i / n;
    cs[i] = std::cos(phi[i]);
    sn[i] = std::sin(phi[i]);
  }

  // Bore grid over the band the ring face sweeps.
  const double z_tdc = geo.top_ring_tdc_z_m;
  const double z_top = z_tdc;
  const double z_bot = z_tdc + stroke + b;
  const int m = num.bore_axial_nodes;
  const double dz_cell = (z_bot - z_top) / m;
  models::BoreFilm film(n, m, z_top, z_bot, geo.bore_m, z_tdc, 0.0);
  res.axial_nodes = m;
  res.bore_phi_rad = phi;
  res.bore_z_m.resize(m);
  res.bore_temperature_K.resize(static_cast<std::size_t>(n) * m);
  const models::Antoine antoine = models::antoine_constants(cfg.oil.species);
  const double h_d =
      models::mass_transfer_coefficient_m_per_s({bore.gas_htc_W_per_m2K, bore.gas_density_kg_per_m3,
                                                 bore.gas_cp_J_per_kgK, bore.gas_lewis_number});
  const double rho_oil = cfg.oil.lubricant.density_kg_per_m3;
  for (int k = 0; k < m; ++k) res.bore_z_m[k] = film.axial_centre_m(k);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < m; ++k) {
      const double t = bore.temperature_K(phi[i], res.bore_z_m[k]);
      res.bore_temperature_K[static_cast<std::size_t>(i) * m + k] = t;
      film.set_evaporation_rate(
          i, k, models::evaporation_rate(antoine, h_d, t, rho_oil).film_rate_m_per_s);
    }
  }

  // Dry fit at top-ring reversal (no oil, elastic pressure and no gas).
  {
    Eigen::VectorXd dv(n);
    for (int i = 0; i < n; ++i) dv[i] = bore.distortion_m(phi[i], z_tdc + 0.5 * b);
    const auto fit = fe.dry_fit(dv, p_e, 0.0);
    res.dry_fit_clearance_m.assign(fit.clearance_m.data(), fit.clearance_m.data() + n);
  }

  // Section inputs common to every node.
  models::SectionInputs base;
  base.contact = {bore.sigma_m, bore.sigma_beta_eta, bore.sigma_over_beta,
                  models::composite_modulus_Pa(ring.youngs_modulus_Pa, ring.poisson_ratio,
                                               bore.youngs_modulus_Pa, bore.poisson_ratio)};
  base.boundary_friction_coefficient = bore.boundary_friction;
  base.boundary = num.boundary == "reynolds" ? models::PressureBoundary::kReynolds
                                             : models::PressureBoundary::kHalfSommerfeld;
  base.nodes = num.nodes_across;
  base.tolerance = num.tolerance;
  base.ring_wear = ring.wear;
  base.bore_wear = bore.wear;
  base.squeeze = models::SqueezeMode::kImplicit;
  base.time_step_s = dt;
  const double sigma = bore.sigma_m;
  base.warm_start = true;  // each node's solver starts its attachment search from the last x₁

  models::gt_tables_init();
  std::vector<std::unique_ptr<models::RingSectionSolver>> solvers(n);
  for (auto& s : solvers) s = std::make_unique<models::RingSectionSolver>();
  std::vector<models::SectionInputs> in(n, base);
  std::vector<models::SectionResult> out(n);

  const std::size_t sn_total = static_cast<std::size_t>(steps) * n;
  std::vector<double> h(n, 0.0), h_prev(n, 0.0), h_older(n, 0.0), film_left(n, 0.0);
  int steps_done = 0;  // the predictor needs two finished steps
  std::vector<std::uint8_t> barrier(n, 0), barrier_known(n, 0);  // σ barrier, per step
  models::SectionResult scratch;
  std::array<double, 3> t_prev{}, t_older{};
  double t0 = 0.0, tx = 0.0, ty = 0.0;
  bool have_state = false;
  bool prev_fallback = false;          // the last step converged by the load-space solve
  std::vector<double> w_prev(n, 0.0);  // its nodal loads (N/m) …
  double w_prev_f_r = 0.0;             // … and its applied load F_R (N/m)

  std::vector<double> prev_h, prev_supply;  // previous cycle, for the repeat test
  std::vector<double> wear_bore(static_cast<std::size_t>(n) * m, 0.0), wear_ring(n, 0.0);

  Eigen::MatrixXd jac(n + 3, n + 3);
  Eigen::VectorXd rhs(n + 3), net(n);
  std::vector<double> load(n), stiff(n), d(n);
  const std::vector<double> minus_one(n, -1.0);
  // The bordered Newton system both coupling solves share. The caller fills the N×N block
  // (d gap_i / d unknown_j); this adds the columns of the ring's rigid motion (1, cos φ_i,
  // sin φ_i), the three balance rows d(Σ net·{1, 2cos, 2sin}/N)/d unknown_j =
  // −dload_j·{1, 2cos φ_j, 2sin φ_j}/N given as row_factor[j] and scaled by w to metres, and
  // the zero block, then solves J·step = −rhs with rhs's balance rows scaled alike.
  auto solve_bordered = [&](const std::vector<double>& row_factor, double w) {
    for (int i = 0; i < n; ++i) {
      jac(i, n) = 1.0;
      jac(i, n + 1) = cs[i];
      jac(i, n + 2) = sn[i];
    }
    for (int j = 0; j < n; ++j) {
      jac(n, j) = w * row_factor[j] / n;
      jac(n + 1, j) = w * 2.0 * row_factor[j] * cs[j] / n;
      jac(n + 2, j) = w * 2.0 * row_factor[j] * sn[j] / n;
    }
    for (int r = n; r < n + 3; ++r) {
      for (int c = n; c < n + 3; ++c) jac(r, c) = 0.0;
    }
    Eigen::VectorXd scaled = -rhs;
    for (int r = n; r < n + 3; ++r) scaled[r] *= w;
    return Eigen::VectorXd(jac.partialPivLu().solve(scaled));
  };

  for (int cycle = 1; cycle <= num.max_cycles; ++cycle) {
    for (auto* v : {&res.crank_deg, &res.time_s, &res.ring_velocity_m_per_s, &res.ring_z_m,
                    &res.p_cylinder_Pa, &res.p_back_Pa, &res.p_below_Pa}) {
      v->assign(steps, 0.0);
    }
    res.step_converged.assign(steps, 0);
    res.step_iterations.assign(steps, 0);
    for (auto* v :
         {&res.h_min_m, &res.load_hydro_N_per_m, &res.load_asperity_N_per_m, &res.friction_N_per_m,
          &res.x1_over_b, &res.supply_m, &res.film_left_m, &res.bore_film_trr_m}) {
      v->assign(sn_total, 0.0);
    }
    res.regime.assign(sn_total, 0);
    res.status.assign(sn_total, 0);
    std::fill(wear_bore.begin(), wear_bore.end(), 0.0);
    std::fill(wear_ring.begin(), wear_ring.end(), 0.0);
    res.nonconverged_steps = 0;
    res.section_warnings = 0;
    film.reset_ledger();
    const double stored0 = film.stored_m3();

    for (int s = 0; s < steps; ++s) {
      const double theta = s * dtheta;
      const auto pm = models::piston_motion(g, theta, omega);
      const double v = pm.velocity_m_per_s;
      const double z = z_tdc + pm.position_m;
      const double p_cyl = models::modelled_cylinder_pressure_Pa(cfg, theta);
      const double gauge = std::max(p_cyl - op.ambient_pressure_Pa, 0.0);
      const double p_back =
          op.back_pressure_Pa.empty()
              ? op.back_pressure_factor * gauge
              : std::max(op.back_pressure_Pa.at(theta) - op.ambient_pressure_Pa, 0.0);
      const double p_below = op.below_ring_factor * gauge;
      const double tilt = op.piston_tilt_rad.empty() ? 0.0 : op.piston_tilt_rad.at(theta);

      // The ring moves: deposition (down) or pick-up (up).
      film.move_ring(z, film_left);

      // Node inputs.
      const double f_r = (p_back + p_e) * b;
      for (int i = 0; i < n; ++i) {
        auto& x = in[i];
        x.profile = ring.profile_drop_m.empty()
                        ? models::FaceProfile::barrel(b, ring.crown_height_m, ring.crown_offset_m,
                                                      tilt * cs[i])
                        : models::FaceProfile::table(b, ring.profile_drop_m.data(),
                                                     static_cast<int>(ring.profile_drop_m.size()),
                                                     tilt * cs[i]);
        x.ring_velocity_m_per_s = v;
        const double t_oil = bore.temperature_K(phi[i], z + 0.5 * b);
        const auto mu = models::viscosity(cfg.oil.lubricant, t_oil);
        x.viscosity_Pa_s = mu.dynamic_Pa_s;
        x.viscosity_in_range = mu.in_range;
        x.pressure_top_Pa = gauge;
        x.pressure_bottom_Pa = p_below;
        x.applied_load_N_per_m = f_r;
        double supply = 0.0;
        if (v < 0.0 && op.supply != models::SupplyMode::kFlooded) {
          switch (op.supply) {
            case models::SupplyMode::kBoreState:
              supply = film.supply_m(i);
              break;
            case models::SupplyMode::kMap:
              supply = op.supply_map_m.at(phi[i], z);
              break;
            default:
              supply = op.supply_constant_m;
              break;
          }
          // A dry bore still means starvation, not flooding: a tiny film stands for "none".
          supply = std::max(supply, 1e-12);
        }
        x.supplied_film_m = supply;
        d[i] = bore.distortion_m(phi[i], z + 0.5 * b);
        res.supply_m[static_cast<std::size_t>(s) * n + i] = supply;
      }

      const auto t_sec0 = Clock::now();
      if (!have_state) {  // first step ever: every node by its own load balance
        for (int i = 0; i < n; ++i) {
          in[i].squeeze = models::SqueezeMode::kExplicit;
          in[i].squeeze_rate_m_per_s = 0.0;
          (void)solvers[i]->solve_load(in[i], out[i]);
          h[i] = out[i].h_min_m;
          in[i].squeeze = models::SqueezeMode::kImplicit;
        }
        double mean = 0.0;
        for (int i = 0; i < n; ++i) mean += (h[i] - d[i]) / n;
        t0 = -mean;
        tx = ty = 0.0;
        h_prev = h;
        have_state = true;
      }
      sections_s += std::chrono::duration<double>(Clock::now() - t_sec0).count();
      for (int i = 0; i < n; ++i) in[i].previous_h_min_m = h_prev[i];
      // Predictor: linear extrapolation of the last two steps' films (at most ×½ … ×2).
      if (steps_done >= 2) {
        for (int i = 0; i < n; ++i) {
          h[i] = std::clamp(2.0 * h_prev[i] - h_older[i], 0.5 * h_prev[i], 2.0 * h_prev[i]);
        }
        // … and the ring's rigid motion with it, so that the predicted state is consistent.
        t0 = 2.0 * t_prev[0] - t_older[0];
        tx = 2.0 * t_prev[1] - t_older[1];
        ty = 2.0 * t_prev[2] - t_older[2];
      }
      // Branch choice at σ. By PHYSICS.md's flow factors a film at h ≤ σ carries no
      // hydrodynamic load, so the section's load jumps up at σ and a node resting on its
      // asperities (h_b < σ, e.g. after a dead centre) is an equilibrium even when sliding
      // would lift it. The section's own load solve takes the hydrodynamic branch whenever
      // the film at σ can carry F_R; nodes at or below σ restart from it.
      if (sigma > 0.0) {
        const auto tb = Clock::now();
        for (int i = 0; i < n; ++i) {
          if (h[i] > sigma * (1.0 + 1e-3)) continue;
          if (solvers[i]->solve_load(in[i], out[i]) == models::SectionStatus::kConverged &&
              out[i].h_min_m > sigma) {
            h[i] = out[i].h_min_m;
          }
          ++res.section_solves;
          res.film_evaluations += out[i].iterations;
        }
        sections_s += std::chrono::duration<double>(Clock::now() - tb).count();
      }

      // Coupled Newton on (h, t0, tx, ty), globalised: a section that carries no load (a
      // starved node lifted off its supply) has no stiffness, so the stiffness is floored at
      // kStiffnessFloor·F_R/h to keep the Jacobian regular, steps are limited to halve or
      // double a film, and a backtracking line search on the scaled residual rejects steps
      // that make it worse.
      bool converged = false;
      bool used_fallback = false;  // converged by the load-space solve
      int iterations = 0;
      const double load_scale = std::max(f_r, 1.0);
      // The coupling residual for films hh, ring motion (a0, ac, as) and the net loads in
      // `net`: r_i = h_i − d_i + [C·net]_i + a0 + ac cos φ_i + as sin φ_i (m) and the three
      // balances Σ net·{1, 2cos, 2sin}/N (N/m). Returns the merit: the worse of the largest
      // relative gap over coupling_tolerance and the largest balance over tolerance·F_R.
      auto coupling_merit = [&](const std::vector<double>& hh, double a0, double ac, double as,
                                Eigen::VectorXd& r) {
        const Eigen::VectorXd cnet = cmat * net;
        double e0 = 0.0, ec = 0.0, es = 0.0;
        for (int i = 0; i < n; ++i) {
          e0 += net[i] / n;
          ec += 2.0 * net[i] * cs[i] / n;
          es += 2.0 * net[i] * sn[i] / n;
        }
        double gap = 0.0;
        for (int i = 0; i < n; ++i) {
          r[i] = hh[i] - d[i] + cnet[i] + a0 + ac * cs[i] + as * sn[i];
          gap = std::max(gap, std::isfinite(r[i]) ? std::abs(r[i]) / hh[i] : kInfMerit);
        }
        r[n] = e0;
        r[n + 1] = ec;
        r[n + 2] = es;
        const double balance = std::max({std::abs(e0), std::abs(ec), std::abs(es)}) / load_scale;
        return std::max(gap / num.coupling_tolerance, balance / num.tolerance);
      };
      // Residual at the current (h, t), sections solved into out / load / stiff.
      auto residual = [&](const std::vector<double>& hh, double a0, double ac, double as,
                          Eigen::VectorXd& r) {
        const auto ts = Clock::now();
        for (int i = 0; i < n; ++i) {
          (void)solvers[i]->solve_film(in[i], hh[i], out[i]);
          ++res.section_solves;
          res.film_evaluations += out[i].iterations;
          load[i] = out[i].load_hydro_N_per_m + out[i].load_asperity_N_per_m;
          stiff[i] = out[i].stiffness_N_per_m2;
        }
        sections_s += std::chrono::duration<double>(Clock::now() - ts).count();
        for (int i = 0; i < n; ++i) net[i] = f_r - load[i];
        return coupling_merit(hh, a0, ac, as, r);
      };
      std::vector<double> h_try(n);
      Eigen::VectorXd r_try(n + 3);
      auto film_newton = [&]() {
        double merit = residual(h, t0, tx, ty, rhs);
        double best = merit;
        int stalled = 0;
        std::fill(barrier_known.begin(), barrier_known.end(), 0);
        for (; iterations < kMaxCouplingIterations; ++iterations) {
          if (merit <= 1.0) {
            converged = true;
            break;
          }
          // A step whose residual stops falling (a section at a jump of its load curve, e.g.
          // the detachment limit) is reported as not converged rather than ground on.
          if (merit < 0.9 * best) {
            best = merit;
            stalled = 0;
          } else if (++stalled >= kMaxStalledIterations) {
            break;
          }
          const auto tc = Clock::now();
          // Jacobian; the balance rows are scaled by the mean stiffness so all rows are metres.
          double s_mean = 0.0;
          for (int i = 0; i < n; ++i) {
            stiff[i] = std::max(stiff[i], kStiffnessFloor * f_r / h[i]);
            s_mean += stiff[i] / n;
          }
          const double w = 1.0 / s_mean;
          for (int i = 0; i < n; ++i) {
            for (int j = 0; j < n; ++j) jac(i, j) = cmat(i, j) * stiff[j];
            jac(i, i) += 1.0;
          }
          const Eigen::VectorXd step = solve_bordered(stiff, w);
          coupling_s += std::chrono::duration<double>(Clock::now() - tc).count();
          if (!step.allFinite()) break;
          double alpha = 1.0;
          for (int i = 0; i < n; ++i) {  // a film at most halves or doubles per step
            if (step[i] < -0.5 * h[i]) alpha = std::min(alpha, 0.5 * h[i] / -step[i]);
            if (step[i] > h[i]) alpha = std::min(alpha, h[i] / step[i]);
            // A sliding flooded film's load grows steeply as h → σ⁺ (φx → 0) and drops to the
            // asperities' below σ: σ is a barrier it must not jump (at most half the way) —
            // as long as the film at σ⁺ can carry F_R. Near a dead centre (little sliding,
            // high gas load) it may not: then the node may cross to its asperities. Starved
            // nodes may always cross: their capacity at σ⁺ is finite, full boundary is real.
            if (sigma > 0.0 && h[i] > sigma && !out[i].starved && step[i] < 0.0 &&
                h[i] + step[i] < sigma + 0.5 * (h[i] - sigma)) {
              if (!barrier_known[i]) {
                const auto tp = Clock::now();
                (void)solvers[i]->solve_film(in[i], sigma * (1.0 + 1e-6), scratch);
                sections_s += std::chrono::duration<double>(Clock::now() - tp).count();
                ++res.section_solves;
                res.film_evaluations += scratch.iterations;
                barrier[i] = scratch.load_hydro_N_per_m + scratch.load_asperity_N_per_m > f_r;
                barrier_known[i] = true;
              }
              if (barrier[i]) alpha = std::min(alpha, 0.5 * (h[i] - sigma) / -step[i]);
            }
          }
          for (int ls = 0; ls < kMaxLineSearch; ++ls, alpha *= 0.5) {
            for (int i = 0; i < n; ++i) h_try[i] = h[i] + alpha * step[i];
            const double m_try = residual(h_try, t0 + alpha * step[n], tx + alpha * step[n + 1],
                                          ty + alpha * step[n + 2], r_try);
            // Sufficient decrease, or — on the load plateau of detached sections, where the
            // merit cannot fall until the film re-attaches — no increase at the full step.
            if (m_try < (1.0 - 1e-4 * alpha) * merit || (ls == 0 && m_try <= merit) ||
                ls == kMaxLineSearch - 1) {
              h = h_try;
              t0 += alpha * step[n];
              tx += alpha * step[n + 1];
              ty += alpha * step[n + 2];
              rhs = r_try;
              merit = m_try;
              break;
            }
          }
        }
        if (!converged && merit <= 1.0) converged = true;
      };

      // Fallback in load space. Where a section's load jumps — the film-detachment limit of
      // a starved film under approach squeeze (ring_section.hpp, kDetachmentLimit) — F(h)
      // has no root near the jump and the film Newton above stalls. Its inverse, the film
      // h(W) that carries a load W (solve_load), is continuous there: it stays at the limit
      // while W sweeps the jump (dh/dW = 0). So the same balances are solved for the nodal
      // loads W with h = h(W):  h(W) − d + C (F_R − W) + t₀ + t_x cos φ + t_y sin φ = 0,
      // Σ (F_R − W)·{1, cos φ, sin φ} = 0, Jacobian diag(dh/dW) − C and the translations.
      auto load_fallback = [&]() {
        const auto tl = Clock::now();
        // The film Newton's last state stands if the fallback does not converge either.
        const std::vector<double> h_film = h;
        const std::vector<models::SectionResult> out_film = out;
        const double t_film[3] = {t0, tx, ty};
        std::vector<double> w_load(n), w_try(n), dhdw(n), hh(n);
        // Start from the uniform load F_R: it meets the three balances exactly and is the
        // answer of a round bore; the stalled films' loads can be far off (0 or huge). When
        // the load-space solve goes first (the last step converged by it), it continues
        // from the last step's loads scaled to this F_R, which meet the balances as well.
        if (prev_fallback && w_prev_f_r > 0.0) {
          for (int i = 0; i < n; ++i) w_load[i] = w_prev[i] * (f_r / w_prev_f_r);
        } else {
          std::fill(w_load.begin(), w_load.end(), f_r);
        }
        double fallback_sections_s = 0.0;
        // Limit results are reused only once solved in this fallback (out may hold the last
        // step's when the fallback goes first).
        std::vector<std::uint8_t> fresh(n, 0);
        auto residual_w = [&](const std::vector<double>& ww, double a0, double ac, double as,
                              Eigen::VectorXd& r) {
          const auto tw = Clock::now();
          for (int i = 0; i < n; ++i) {
            net[i] = f_r - ww[i];
            // At a detachment limit every load between the asperities' and the attached
            // film's capacity has the same film: no new solve while W stays inside.
            const auto& o = out[i];
            if (fresh[i] != 0 && o.status == models::SectionStatus::kDetachmentLimit &&
                ww[i] > o.load_asperity_N_per_m && ww[i] < o.detachment_capacity_N_per_m) {
              hh[i] = o.h_min_m;
              dhdw[i] = 0.0;
              continue;
            }
            in[i].applied_load_N_per_m = ww[i];
            const auto st = solvers[i]->solve_load(in[i], out[i]);
            fresh[i] = 1;
            ++res.section_solves;
            res.film_evaluations += out[i].iterations;
            hh[i] = out[i].h_min_m;
            const double k = out[i].stiffness_N_per_m2;
            dhdw[i] = st == models::SectionStatus::kDetachmentLimit || !(k > 0.0) ? 0.0 : -1.0 / k;
            in[i].applied_load_N_per_m = f_r;
          }
          fallback_sections_s += std::chrono::duration<double>(Clock::now() - tw).count();
          return coupling_merit(hh, a0, ac, as, r);
        };
        // The ring motion t starts from the film Newton's last value.
        double merit_w = residual_w(w_load, t0, tx, ty, rhs);
        for (int it = 0; it < kMaxCouplingIterations && merit_w > 1.0; ++it, ++iterations) {
          // Unknowns (W, t), rows: gap (m) and the three balances scaled to metres by the
          // mean compliance of the films.
          double c_mean = 0.0;
          for (int i = 0; i < n; ++i) c_mean += std::abs(dhdw[i]) / n;
          const double wscale = c_mean > 0.0 ? c_mean : 1.0 / std::max(f_r, 1.0) * 1e-6;
          for (int i = 0; i < n; ++i) {
            for (int j = 0; j < n; ++j) jac(i, j) = -cmat(i, j);
            jac(i, i) += dhdw[i];
          }
          const Eigen::VectorXd step = solve_bordered(minus_one, wscale);
          if (!step.allFinite()) break;
          double alpha = 1.0;
          for (int i = 0; i < n; ++i) {  // loads stay positive, at most ×10 per step
            if (step[i] < -0.9 * w_load[i]) alpha = std::min(alpha, 0.9 * w_load[i] / -step[i]);
            if (step[i] > 9.0 * w_load[i]) alpha = std::min(alpha, 9.0 * w_load[i] / step[i]);
          }
          bool moved = false;
          for (int ls = 0; ls < kMaxLineSearch; ++ls, alpha *= 0.5) {
            for (int i = 0; i < n; ++i) w_try[i] = w_load[i] + alpha * step[i];
            const double m_try = residual_w(w_try, t0 + alpha * step[n], tx + alpha * step[n + 1],
                                            ty + alpha * step[n + 2], r_try);
            if (m_try < merit_w || ls == kMaxLineSearch - 1) {
              moved = m_try < merit_w;
              w_load = w_try;
              t0 += alpha * step[n];
              tx += alpha * step[n + 1];
              ty += alpha * step[n + 2];
              rhs = r_try;
              merit_w = m_try;
              break;
            }
          }
          if (!moved) break;
        }
        if (merit_w <= 1.0) {
          converged = true;
          used_fallback = true;
          h = hh;
          for (int i = 0; i < n; ++i) {  // outputs of cached limit nodes at their final load
            const double carried = out[i].load_hydro_N_per_m + out[i].load_asperity_N_per_m;
            if (std::abs(carried - w_load[i]) > num.tolerance * load_scale) {
              in[i].applied_load_N_per_m = w_load[i];
              (void)solvers[i]->solve_load(in[i], out[i]);
              ++res.section_solves;
              res.film_evaluations += out[i].iterations;
              in[i].applied_load_N_per_m = f_r;
            }
          }
        } else {
          h = h_film;
          out = out_film;
          t0 = t_film[0];
          tx = t_film[1];
          ty = t_film[2];
        }
        const double fallback_s = std::chrono::duration<double>(Clock::now() - tl).count();
        sections_s += fallback_sections_s;
        coupling_s += fallback_s - fallback_sections_s;
      };
      // A step next to one that needed the load-space solve with sections at their
      // detachment limits usually needs it too: it goes first there, and the film Newton,
      // which would only stall, runs when it does not converge.
      auto at_limit = [&]() {
        return std::any_of(out.begin(), out.end(), [](const models::SectionResult& o) {
          return o.status == models::SectionStatus::kDetachmentLimit;
        });
      };
      if (prev_fallback) {
        load_fallback();
        if (!converged) film_newton();
        prev_fallback = converged && used_fallback && at_limit();
      } else {
        film_newton();
        if (!converged) load_fallback();
        prev_fallback = converged && used_fallback && at_limit();
      }
      if (prev_fallback) {
        for (int i = 0; i < n; ++i)
          w_prev[i] = out[i].load_hydro_N_per_m + out[i].load_asperity_N_per_m;
        w_prev_f_r = f_r;
      }
      if (!converged) ++res.nonconverged_steps;

      res.crank_deg[s] = theta;
      res.time_s[s] = s * dt;
      res.ring_velocity_m_per_s[s] = v;
      res.ring_z_m[s] = z;
      res.p_cylinder_Pa[s] = p_cyl;
      res.p_back_Pa[s] = p_back;
      res.p_below_Pa[s] = p_below;
      res.step_converged[s] = converged ? 1 : 0;
      res.step_iterations[s] = iterations;
      for (int i = 0; i < n; ++i) {
        const auto& r = out[i];
        const std::size_t q = static_cast<std::size_t>(s) * n + i;
        res.h_min_m[q] = h[i];
        res.load_hydro_N_per_m[q] = r.load_hydro_N_per_m;
        res.load_asperity_N_per_m[q] = r.load_asperity_N_per_m;
        res.friction_N_per_m[q] = r.friction_N_per_m;
        res.x1_over_b[q] = r.x1_over_b;
        res.film_left_m[q] = r.film_left_m;
        res.regime[q] = static_cast<std::uint8_t>(r.regime);
        res.status[q] = static_cast<std::uint8_t>(r.status);
        if (r.status != models::SectionStatus::kConverged) ++res.section_warnings;
        res.bore_film_trr_m[q] = film.film_m(i, 0);
        film_left[i] = v > 0.0 ? r.film_left_m : 0.0;  // deposited only behind a descending ring
        // Archard wear: bore volume per unit circumference spread over the cells under the
        // ring's face [z, z + b]; ring face depth = volume / b.
        const double vol = r.bore_wear_rate_m2_per_s * dt;
        const int k_lo = std::max(0, static_cast<int>((z - z_top) / dz_cell) - 1);
        const int k_hi = std::min(m - 1, static_cast<int>((z + b - z_top) / dz_cell) + 1);
        for (int k = k_lo; k <= k_hi; ++k) {
          const double c0 = z_top + k * dz_cell;
          const double overlap = std::max(0.0, std::min(c0 + dz_cell, z + b) - std::max(c0, z));
          wear_bore[static_cast<std::size_t>(i) * m + k] += vol / b * overlap / dz_cell;
        }
        wear_ring[i] += r.ring_wear_rate_m2_per_s * dt / b;
      }
      h_older = h_prev;
      t_older = t_prev;
      t_prev = {t0, tx, ty};
      ++steps_done;
      h_prev = h;

      // Evaporation of the exposed film.
      film.evaporate(dt);
      if (std::abs(theta - 180.0) < 0.5 * dtheta) {
        res.bore_film_after_intake_m.assign(film.films().begin(), film.films().end());
      }
      if (std::abs(theta - 540.0) < 0.5 * dtheta) {
        res.bore_film_after_power_m.assign(film.films().begin(), film.films().end());
      }
      if (progress) progress({cycle, num.max_cycles, s, steps});
    }

    const auto& l = film.ledger();
    MassBalance mb{l.deposited_m3, l.evaporated_m3, l.picked_up_m3, film.stored_m3() - stored0,
                   0.0};
    const double booked = mb.deposited_m3 - mb.evaporated_m3 - mb.picked_up_m3;
    mb.residual_rel = mb.deposited_m3 > 0.0
                          ? std::abs(mb.stored_change_m3 - booked) / mb.deposited_m3
                          : std::abs(mb.stored_change_m3 - booked);
    res.mass.push_back(mb);
    res.cycles_run = cycle;

    if (!prev_h.empty()) {  // repeat test on the film and supply histories
      double hmax = 0.0, smax = 0.0, dh = 0.0, ds = 0.0;
      for (std::size_t q = 0; q < sn_total; ++q) {
        hmax = std::max(hmax, std::abs(prev_h[q]));
        smax = std::max(smax, std::abs(prev_supply[q]));
        dh = std::max(dh, std::abs(res.h_min_m[q] - prev_h[q]));
        ds = std::max(ds, std::abs(res.supply_m[q] - prev_supply[q]));
      }
      res.repeat_error = std::max(hmax > 0 ? dh / hmax : dh, smax > 0 ? ds / smax : ds);
      if (res.repeat_error <= num.repeat_tolerance) {
        res.repeated = true;
        break;
      }
    }
    prev_h = res.h_min_m;
    prev_supply = res.supply_m;
  }
  res.bore_wear_m = wear_bore;
  res.ring_wear_m = wear_ring;
  res.wall_s = std::chrono::duration<double>(Clock::now() - t_start).count();
  res.sections_s = sections_s;
  res.coupling_s = coupling_s;
  return res;
}

}  // namespace ringguard::offline
