#include "ringguard/offline/ring_tables.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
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
  if (!issues.empty()) throw std::invalid_argument(models::issues_text(issues));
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

namespace {

void check_grid(const RingTableGrid& grid) {
  if (grid.film_nodes < 2 || grid.supply_nodes < 2 || grid.gas_intervals < 1 ||
      grid.squeeze_intervals < 1 || grid.asperity_nodes < 2 ||
      !(grid.film_log_max > grid.film_log_min) ||
      !(grid.temperature_max_K > grid.temperature_min_K) || !(grid.temperature_step_K > 0.0)) {
    throw std::invalid_argument(
        "ring table grid: node counts ≥ 2 (intervals ≥ 1), ranges "
        "increasing, temperature step > 0");
  }
}

// Column c of the layout: face, (X, G, Ŝ) indices and its η node count.
struct Column {
  bool up{true};
  std::size_t ix{0}, ig{0}, is{0}, npsi{1};
};

Column column_of(const models::RingTables& t, std::size_t col) {
  const std::size_t nx = t.upstroke.film.size(), ng = t.upstroke.gas.size(),
                    ns = t.upstroke.squeeze.size();
  Column c;
  c.up = col < nx * ng * ns;
  std::size_t rem = c.up ? col : col - nx * ng * ns;
  c.is = rem % ns;
  rem /= ns;
  c.ig = rem % ng;
  c.ix = rem / ng;
  c.npsi = (c.up ? t.upstroke : t.downstroke).supply.size();
  return c;
}

// Columns of part `index` of `count` (c ≡ index mod count) and their offsets (floats) into
// the part's values.
struct PartPlan {
  std::vector<std::size_t> cols;
  std::vector<std::size_t> offset;  // cols.size() + 1
};

PartPlan plan_part(const models::RingTables& t, std::size_t columns, int index, int count) {
  PartPlan p;
  p.offset.push_back(0);
  for (std::size_t c = static_cast<std::size_t>(index); c < columns;
       c += static_cast<std::size_t>(count)) {
    p.cols.push_back(c);
    p.offset.push_back(p.offset.back() + column_of(t, c).npsi * models::kFaceQuantities);
  }
  return p;
}

}  // namespace

std::size_t ring_table_columns(const RingTableGrid& grid) {
  return 2 * static_cast<std::size_t>(grid.film_nodes) *
         (static_cast<std::size_t>(grid.gas_intervals) + 1) *
         (2 * static_cast<std::size_t>(grid.squeeze_intervals) + 1);
}

std::string ring_table_grid_text(const RingTableGrid& g) {
  const auto f = [](const char* k, double v) {
    // The shortest of 15 or 17 significant digits that reads back as v (exact, and -6.9 stays
    // "-6.9" rather than "-6.9000000000000004").
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.15g", v);
    if (std::strtod(buf, nullptr) != v) std::snprintf(buf, sizeof buf, "%.17g", v);
    return std::string(k) + "=" + buf;
  };
  return f("film_log_min", g.film_log_min) + " " + f("film_log_max", g.film_log_max) + " " +
         f("film_nodes", g.film_nodes) + " " + f("supply_nodes", g.supply_nodes) + " " +
         f("gas_intervals", g.gas_intervals) + " " + f("squeeze_intervals", g.squeeze_intervals) +
         " " + f("asperity_nodes", g.asperity_nodes) + " " +
         f("temperature_min_K", g.temperature_min_K) + " " +
         f("temperature_max_K", g.temperature_max_K) + " " +
         f("temperature_step_K", g.temperature_step_K);
}

models::RingTables ring_table_layout(const RingTableGrid& grid) {
  check_grid(grid);
  models::RingTables t;
  for (auto* f : {&t.upstroke, &t.downstroke}) {
    f->film = models::uniform_nodes(grid.film_log_min, grid.film_log_max, grid.film_nodes);
    f->gas = models::cubic_nodes(grid.gas_intervals);
    f->squeeze = models::signed_cubic_nodes(grid.squeeze_intervals);
  }
  t.upstroke.supply = models::uniform_nodes(0.0, 1.0, grid.supply_nodes);
  t.downstroke.supply = {1.0};  // the cycle solve floods every downstroke
  const std::size_t nx = t.upstroke.film.size(), ng = t.upstroke.gas.size(),
                    ns = t.upstroke.squeeze.size(), nr = t.upstroke.supply.size();
  t.upstroke.values.assign(nx * nr * ng * ns * models::kFaceQuantities, 0.0F);
  t.downstroke.values.assign(nx * ng * ns * models::kFaceQuantities, 0.0F);
  for (auto* f : {&t.upstroke, &t.downstroke}) {
    f->inlet.assign(nx * ng * ns, 0.0);
    f->detach.assign(nx * ng * ns, 0.0);
  }
  return t;
}

void ring_table_constants(const models::EngineConfig& cfg, const RingTableGrid& grid,
                          models::RingTables& t) {
  check_config(cfg);
  check_grid(grid);
  models::gt_tables_init();
  const models::SectionInputs base = section_inputs(cfg);
  const double sigma = cfg.bore.sigma_m;
  t.sigma_m = sigma;
  t.width_m = cfg.ring.axial_width_m;
  t.curvature_per_m = curvature_per_m(cfg);
  t.below_ring_factor = cfg.operating.below_ring_factor;
  t.boundary_friction = cfg.bore.boundary_friction;
  t.regime_share = base.regime_share;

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
}

RingTablePart generate_ring_table_part(
    const models::EngineConfig& cfg, const RingTableGrid& grid, int index, int count,
    const std::function<void(const RingTableProgress&)>& progress, int threads,
    RingTableReport* report) {
  check_config(cfg);
  if (count < 1 || index < 0 || index >= count) {
    throw std::invalid_argument("ring tables: part " + std::to_string(index) + " of " +
                                std::to_string(count) + " (accepted: 0 <= index < count)");
  }
  const models::RingTables t = ring_table_layout(grid);  // checks the grid
  const auto t_start = std::chrono::steady_clock::now();
  models::gt_tables_init();
  const models::SectionInputs base = section_inputs(cfg);
  const double sigma = cfg.bore.sigma_m;
  const double b = cfg.ring.axial_width_m;
  const double alpha = curvature_per_m(cfg);
  const double factor = cfg.operating.below_ring_factor;

  RingTablePart part;
  part.index = index;
  part.count = count;
  part.columns = ring_table_columns(grid);
  const PartPlan plan = plan_part(t, part.columns, index, count);
  part.values.assign(plan.offset.back(), 0.0F);
  part.inlet.assign(plan.cols.size(), 0.0);
  part.detach.assign(plan.cols.size(), 0.0);
  const std::size_t total = plan.offset.back() / models::kFaceQuantities;
  std::atomic<std::size_t> done{0}, warnings{0}, failures{0};
  std::mutex progress_mutex;
  const std::size_t report_every = std::max<std::size_t>(total / 200, 1);

  auto solve_range = [&](const tbb::blocked_range<std::size_t>& range) {
    auto solver = std::make_unique<models::RingSectionSolver>();
    auto out = std::make_unique<models::SectionResult>();
    models::SectionInputs in = base;
    std::size_t local_warn = 0, local_fail = 0, local_done = 0;
    for (std::size_t k_col = range.begin(); k_col != range.end(); ++k_col) {
      const Column cl = column_of(t, plan.cols[k_col]);
      const bool up = cl.up;
      const models::RingTables::Face& face = up ? t.upstroke : t.downstroke;
      const std::size_t npsi = cl.npsi;
      float* col_values = part.values.data() + plan.offset[k_col];
      const double h = sigma * (1.0 + std::exp(face.film[cl.ix]));
      // Source shares: gas G, squeeze Ŝ(1 − G), sliding (1 − G)(1 − |Ŝ|).
      double g_share = face.gas[cl.ig];
      double c_share = face.squeeze[cl.is] * (1.0 - g_share);
      double u_share = (1.0 - g_share) * (1.0 - std::abs(face.squeeze[cl.is]));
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
        float* v = col_values + k * models::kFaceQuantities;
        if (flooded && k + 1 < npsi) {  // the flooded film needs no oil: every ψ is flooded
          const float* f = col_values + (npsi - 1) * models::kFaceQuantities;
          std::copy(f, f + models::kFaceQuantities, v);
          continue;
        }
        const models::SectionStatus st = solver->solve_film(in, h, *out);
        if (st != models::SectionStatus::kConverged) ++local_warn;
        if (k + 1 == npsi) {
          q_fl = out->inlet_flux_m2_per_s;
          part.inlet[k_col] = mu * q_fl / (n_src * h);
          if (up && q_fl > 0.0 && npsi > 1) {
            psi_det = std::clamp(min_inlet_flux(*solver, in, h) / q_fl, 0.0, 1.0 - 1e-6);
          }
          part.detach[k_col] = psi_det;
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
  const tbb::blocked_range<std::size_t> all(0, plan.cols.size(), 16);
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
  part.solves = total;
  part.warnings = warnings.load();
  if (report != nullptr) {
    report->solves = total;
    report->warnings = part.warnings;
    report->wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  }
  return part;
}

void assemble_ring_tables(std::span<const RingTablePart> parts, models::RingTables& t) {
  const auto bad = [](const std::string& what) {
    throw std::invalid_argument("assemble_ring_tables: " + what);
  };
  if (parts.empty()) bad("no parts");
  const std::size_t nx = t.upstroke.film.size(), ng = t.upstroke.gas.size(),
                    ns = t.upstroke.squeeze.size();
  const std::size_t columns = 2 * nx * ng * ns;
  const int count = parts.front().count;
  std::vector<int> seen(static_cast<std::size_t>(std::max(count, 1)), 0);
  for (const RingTablePart& p : parts) {
    const std::string name = "part " + std::to_string(p.index) + " of " + std::to_string(p.count);
    if (p.count != count) {
      bad(name + ": parts of " + std::to_string(count) + " and of " + std::to_string(p.count) +
          " mixed");
    }
    if (p.index < 0 || p.index >= count) bad(name + ": index outside [0, count)");
    if (p.columns != columns) {
      bad(name + ": made for " + std::to_string(p.columns) + " columns, the tables have " +
          std::to_string(columns) + " (another grid)");
    }
    if (++seen[static_cast<std::size_t>(p.index)] > 1) bad(name + ": given twice");
    const PartPlan plan = plan_part(t, columns, p.index, count);
    if (p.values.size() != plan.offset.back() || p.inlet.size() != plan.cols.size() ||
        p.detach.size() != plan.cols.size()) {
      bad(name + ": " + std::to_string(p.values.size()) + " values and " +
          std::to_string(p.inlet.size()) + " columns, expected " +
          std::to_string(plan.offset.back()) + " and " + std::to_string(plan.cols.size()));
    }
    for (std::size_t k = 0; k < plan.cols.size(); ++k) {
      const Column cl = column_of(t, plan.cols[k]);
      models::RingTables::Face& face = cl.up ? t.upstroke : t.downstroke;
      const std::size_t column = (cl.ix * ng + cl.ig) * ns + cl.is;
      face.inlet[column] = p.inlet[k];
      face.detach[column] = p.detach[k];
      for (std::size_t e = 0; e < cl.npsi; ++e) {
        const std::size_t node = ((cl.ix * cl.npsi + e) * ng + cl.ig) * ns + cl.is;
        std::copy_n(p.values.data() + plan.offset[k] + e * models::kFaceQuantities,
                    models::kFaceQuantities, face.values.data() + node * models::kFaceQuantities);
      }
    }
  }
  for (int i = 0; i < count; ++i) {
    if (seen[static_cast<std::size_t>(i)] == 0) {
      bad("part " + std::to_string(i) + " of " + std::to_string(count) + " missing");
    }
  }
}

models::RingTables generate_ring_tables(
    const models::EngineConfig& cfg, const RingTableGrid& grid,
    const std::function<void(const RingTableProgress&)>& progress, int threads,
    RingTableReport* report) {
  check_config(cfg);
  const auto t_start = std::chrono::steady_clock::now();
  models::RingTables t = ring_table_layout(grid);
  RingTablePart part = generate_ring_table_part(cfg, grid, 0, 1, progress, threads, report);
  assemble_ring_tables(std::span<const RingTablePart>(&part, 1), t);
  ring_table_constants(cfg, grid, t);
  if (report != nullptr) {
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
