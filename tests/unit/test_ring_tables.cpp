// Ring tables (models/ring_tables.hpp, offline/ring_tables.hpp) against what they stand for:
// direct section solves at random off-grid conditions (film by the load balance and load at a
// given film), the closed-form parabolic squeeze film, the 1-D property laws; the generator's
// determinism across thread counts; the reduced estimator's implicit squeeze against an
// independent backward-Euler march of the closed form, its stability at 1 ms steps, its
// no-allocation contract and its input checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "no_alloc.hpp"
#include "ring_test_config.hpp"
#include "ringguard/models/cylinder_pressure.hpp"
#include "ringguard/models/evaporation.hpp"
#include "ringguard/models/lubricant.hpp"
#include "ringguard/models/ring_estimator.hpp"
#include "ringguard/models/ring_section.hpp"
#include "ringguard/models/ring_tables.hpp"
#include "ringguard/offline/cycle.hpp"
#include "ringguard/offline/estimator_validation.hpp"
#include "ringguard/offline/ring_tables.hpp"
#include "rng.hpp"

namespace {

namespace m = ringguard::models;
namespace o = ringguard::offline;

// The optical engine (struct defaults) with the coarse face grid the cycle tests use.
using ringguard::test::table_grid_from_env;

m::EngineConfig coarse(int nodes_around = 31) {
  return ringguard::test::coarse_ring_config(nodes_around);
}

const m::RingTables& tables() {
  static const m::RingTables t = [] {
    o::RingTableReport rep;
    m::RingTables r = o::generate_ring_tables(coarse(), table_grid_from_env(), {}, 0, &rep);
    std::printf("ring tables: %zu section solves (%zu warnings) in %.2f s, %.2f MiB\n", rep.solves,
                rep.warnings, rep.wall_s, r.bytes() / 1048576.0);
    return r;
  }();
  return t;
}

// Independent root finder for the table side: bisection in ln h on F_h + F_a = F_R over the
// hydrodynamic branch (h > σ), 200 halvings.
double table_film(const m::RingTablesView& t, const m::NodeConditions& c, double f_r) {
  double lo = t.sigma_m * (1.0 + 1e-9), hi = 1e-3;
  auto r = [&](double h) {
    const auto s = m::reduced_section(t, c, h);
    return s.load_hydro_N_per_m + s.load_asperity_N_per_m - f_r;
  };
  if (r(lo) < 0.0) return NAN;
  for (int i = 0; i < 200; ++i) {
    const double mid = std::sqrt(lo * hi);
    (r(mid) > 0.0 ? lo : hi) = mid;
  }
  return std::sqrt(lo * hi);
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * (v.size() - 1))];
}

TEST(RingTables, FilmMatchesDirectSectionSolvesOffGrid) {
  const m::EngineConfig cfg = coarse();
  const m::RingTablesView t = tables().view();
  m::SectionInputs in = o::section_inputs(cfg);
  in.tolerance = 1e-9;
  m::RingSectionSolver solver;
  m::SectionResult res;
  auto rng = ringguard::test::test_rng();
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::vector<double> err_film, err_load;
  int skipped = 0;
  for (int k = 0; k < 600; ++k) {
    const bool up = k % 2 == 0;
    const double speed = std::exp(std::log(0.2) + uni(rng) * std::log(8.0 / 0.2));
    const double mu = 0.005 + 0.025 * uni(rng);
    const double p_top = uni(rng) < 0.3 ? 0.0 : 2e6 * std::pow(uni(rng), 2.0);
    const double hdot = (uni(rng) < 0.5 ? -1.0 : 1.0) * std::pow(10.0, -5.0 + 3.0 * uni(rng));
    const double supply = (up && uni(rng) < 0.8) ? 0.05e-6 * std::pow(60.0, uni(rng)) : 0.0;
    const double f_r = 100.0 + 2900.0 * uni(rng);
    in.ring_velocity_m_per_s = up ? -speed : speed;
    in.viscosity_Pa_s = mu;
    in.pressure_top_Pa = p_top;
    in.pressure_bottom_Pa = cfg.operating.below_ring_factor * p_top;
    in.squeeze = m::SqueezeMode::kExplicit;
    in.squeeze_rate_m_per_s = hdot;
    in.supplied_film_m = supply;
    in.applied_load_N_per_m = f_r;
    const m::SectionStatus st = solver.solve_load(in, res);
    if (st != m::SectionStatus::kConverged || res.h_min_m < 1.05 * t.sigma_m ||
        !(res.stiffness_N_per_m2 > 0.0)) {  // rising-load roots are not physical equilibria
      ++skipped;  // asperity-only or detachment-limit films: not a table question
      continue;
    }
    m::NodeConditions c;
    c.ring_velocity_m_per_s = in.ring_velocity_m_per_s;
    c.viscosity_Pa_s = mu;
    c.pressure_top_Pa = p_top;
    c.supplied_film_m = supply;
    c.squeeze_rate_m_per_s = hdot;
    const double h_tab = table_film(t, c, f_r);
    ASSERT_TRUE(std::isfinite(h_tab)) << k;
    err_film.push_back(std::abs(h_tab - res.h_min_m) / res.h_min_m);
    if (err_film.back() > 0.05 && std::getenv("RINGGUARD_TABLE_DEBUG") != nullptr) {
      std::printf(
          "  %s U %.3g mu %.3g p %.3g hdot %.3g hbar %.3g F_R %.4g: h %.4g (x1 %.3f %s) "
          "tables %.4g\n",
          up ? "up" : "down", speed, mu, p_top, hdot, supply, f_r, res.h_min_m, res.x1_over_b,
          m::to_string(res.regime), h_tab);
    }
    const auto s = m::reduced_section(t, c, res.h_min_m);
    err_load.push_back(std::abs(s.load_hydro_N_per_m + s.load_asperity_N_per_m - f_r) / f_r);
  }
  ASSERT_GT(err_film.size(), 300u);
  const double med = percentile(err_film, 0.5), p95 = percentile(err_film, 0.95),
               mx = percentile(err_film, 1.0);
  std::printf(
      "tables vs direct section solves (%zu points, %d skipped): film error median %.3f %%, "
      "p95 %.3f %%, max %.3f %%; load error at the direct film median %.3f %%, p95 %.3f %%\n",
      err_film.size(), skipped, 100 * med, 100 * p95, 100 * mx, 100 * percentile(err_load, 0.5),
      100 * percentile(err_load, 0.95));
  EXPECT_LE(med, 0.01);
  EXPECT_LE(p95, 0.03);
}

// Mid-cell checks: at the centre of every sampled cell the interpolant against a direct
// prescribed-film solve at the same (X, η, G, Ŝ) (physical conditions built from them).
TEST(RingTables, MidCellLoadAgainstDirectSolves) {
  const m::EngineConfig cfg = coarse();
  const m::RingTables& tab = tables();
  const m::RingTablesView t = tab.view();
  m::SectionInputs in = o::section_inputs(cfg);
  m::RingSectionSolver solver;
  m::SectionResult res;
  const double sigma = t.sigma_m, alpha = t.curvature_per_m, b = t.width_m;
  std::vector<double> err;
  const auto& f = tab.upstroke;
  for (std::size_t ix = 0; ix + 1 < f.film.size(); ix += 3) {
    for (std::size_t ir = 0; ir + 1 < f.supply.size(); ir += 4) {
      for (std::size_t ig = 0; ig + 1 < f.gas.size(); ig += 2) {
        for (std::size_t is = 0; is + 1 < f.squeeze.size(); is += 2) {
          const double X = 0.5 * (f.film[ix] + f.film[ix + 1]);
          const double eta = 0.5 * (f.supply[ir] + f.supply[ir + 1]);
          const double G = 0.5 * (f.gas[ig] + f.gas[ig + 1]);
          const double S = 0.5 * (f.squeeze[is] + f.squeeze[is + 1]);
          const double h = sigma * (1.0 + std::exp(X));
          const double n_src = 500.0, mu = 0.02;
          const double a = (1.0 - G) * (1.0 - std::abs(S)) * n_src, c = S * (1.0 - G) * n_src;
          in.ring_velocity_m_per_s = -a * alpha * h / mu;
          in.viscosity_Pa_s = mu;
          in.squeeze_rate_m_per_s = c * std::pow(alpha * h, 1.5) / mu;
          in.pressure_top_Pa = G * n_src / b;
          in.pressure_bottom_Pa = cfg.operating.below_ring_factor * in.pressure_top_Pa;
          in.supplied_film_m = 0.0;  // flooded first: its intake q_fl sets h̄ = ψ·q_fl/U
          (void)solver.solve_film(in, h, res);
          const double psi_det = std::clamp(
              m::sample_column(t.upstroke, t.upstroke.detach_psi, X, G, S).value, 0.0, 1.0);
          const double psi = psi_det + eta * (1.0 - psi_det);
          in.supplied_film_m =
              std::max(psi * res.inlet_flux_m2_per_s / std::abs(in.ring_velocity_m_per_s), 1e-12);
          (void)solver.solve_film(in, h, res);
          m::NodeConditions nc;
          nc.ring_velocity_m_per_s = in.ring_velocity_m_per_s;
          nc.viscosity_Pa_s = mu;
          nc.pressure_top_Pa = in.pressure_top_Pa;
          nc.supplied_film_m = in.supplied_film_m;
          nc.squeeze_rate_m_per_s = in.squeeze_rate_m_per_s;
          const auto s = m::reduced_section(t, nc, h);
          // Relative to the larger of the load and 10 % of the source scale (a detached or
          // cavitated film carries ~0).
          err.push_back(std::abs(s.load_hydro_N_per_m - res.load_hydro_N_per_m) /
                        std::max(std::abs(res.load_hydro_N_per_m), 0.1 * n_src));
        }
      }
    }
  }
  std::printf(
      "mid-cell hydrodynamic load error (%zu cells): median %.3f %%, p95 %.3f %%, "
      "max %.3f %%\n",
      err.size(), 100 * percentile(err, 0.5), 100 * percentile(err, 0.95),
      100 * percentile(err, 1.0));
  EXPECT_LE(percentile(err, 0.5), 0.02);
}

// The face interpolation against its definition, written out independently: the sum over the
// 16 corners of the product of the four hat weights times the corner's value, in double, and
// its partials as the same sum with one weight replaced by ±1/cell width. Random points in
// random cells of both faces, and every 8th at a node (the table's own values; no partials).
TEST(RingTables, FaceSampleIsTheMultilinearSumOverItsCorners) {
  const m::RingTablesView t = tables().view();
  std::mt19937_64 rng = ringguard::test::test_rng();
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  double worst_q = 0.0, worst_d = 0.0, worst_load = 0.0;
  int samples = 0;
  for (const m::FaceTableView* f : {&t.upstroke, &t.downstroke}) {
    const m::AxisView* ax[4] = {&f->film, &f->supply, &f->gas, &f->squeeze};
    std::size_t dims[4];
    for (int a = 0; a < 4; ++a) dims[a] = ax[a]->nodes.size();
    auto value = [&](const std::size_t(&i)[4], int q) {
      const std::size_t node = ((i[0] * dims[1] + i[1]) * dims[2] + i[2]) * dims[3] + i[3];
      return static_cast<double>(
          f->values[node * m::kFaceQuantities + static_cast<std::size_t>(q)]);
    };
    for (int trial = 0; trial < 400; ++trial) {
      std::size_t cell[4];
      double w[4], x[4], inv_width[4];
      const bool at_node = trial % 8 == 0;
      for (int a = 0; a < 4; ++a) {
        if (dims[a] == 1) {  // a one-node axis (the downstroke's supply): that node alone
          cell[a] = 0;
          w[a] = 0.0;
          x[a] = ax[a]->nodes[0];
          inv_width[a] = 0.0;
          continue;
        }
        cell[a] = std::min(static_cast<std::size_t>(u01(rng) * static_cast<double>(dims[a] - 1)),
                           dims[a] - 2);
        const double lo = ax[a]->nodes[cell[a]], hi = ax[a]->nodes[cell[a] + 1];
        w[a] = at_node ? 0.0 : 0.02 + 0.96 * u01(rng);
        x[a] = lo + w[a] * (hi - lo);
        w[a] = (x[a] - lo) / (hi - lo);
        inv_width[a] = 1.0 / (hi - lo);
      }
      const m::FaceSample s = m::sample_face(*f, x[0], x[1], x[2], x[3]);
      // Relative to the cell's value scale: the largest |corner value| of the quantity. On a
      // one-node axis the upper corner is the node itself, with weight w = 0 (and ∂w = 0).
      constexpr int kq = static_cast<int>(m::kFaceQuantities);
      double q_ref[kq] = {}, d_ref[kq][4] = {}, scale[kq] = {};
      for (int c = 0; c < 16; ++c) {
        std::size_t i[4];
        double weight = 1.0, dweight[4] = {1.0, 1.0, 1.0, 1.0};
        for (int a = 0; a < 4; ++a) {
          const bool upper = ((c >> a) & 1) != 0;
          i[a] = cell[a] + (upper && dims[a] > 1 ? 1 : 0);
          const double wa = upper ? w[a] : 1.0 - w[a];
          weight *= wa;
          for (int b = 0; b < 4; ++b) {
            dweight[b] *= b == a ? (upper ? inv_width[a] : -inv_width[a]) : wa;
          }
        }
        for (int q = 0; q < kq; ++q) {
          q_ref[q] += weight * value(i, q);
          for (int b = 0; b < 4; ++b) d_ref[q][b] += dweight[b] * value(i, q);
          scale[q] = std::max(scale[q], std::abs(value(i, q)));
        }
      }
      for (int q = 0; q < kq; ++q) {
        if (scale[q] > 0.0) worst_q = std::max(worst_q, std::abs(s.q[q] - q_ref[q]) / scale[q]);
      }
      // The load against its own value, where it is not a near-cancellation of its corners:
      // what the load balance sees (single-precision tree, ring_tables.cpp).
      if (std::abs(q_ref[m::kLoad]) > 1e-3 * scale[m::kLoad]) {
        worst_load = std::max(
            worst_load, std::abs(s.q[m::kLoad] - q_ref[m::kLoad]) / std::abs(q_ref[m::kLoad]));
      }
      for (int q = 0; q < kq && !at_node; ++q) {  // at a node the partials are one-sided
        const double d_got[4] = {s.d_dX[q], s.d_deta[q], s.d_dG[q], s.d_dS[q]};
        for (int b = 0; b < 4; ++b) {
          if (scale[q] > 0.0 && inv_width[b] > 0.0) {  // not along a one-node axis
            worst_d =
                std::max(worst_d, std::abs(d_got[b] - d_ref[q][b]) / (scale[q] * inv_width[b]));
          }
        }
      }
      ++samples;
    }
  }
  std::printf(
      "face sample vs the corner sum (%d samples): values %.2e, partials %.2e "
      "(relative to the cell's largest value); load %.2e of its own value\n",
      samples, worst_q, worst_d, worst_load);
  EXPECT_LE(worst_q, 1e-6);
  EXPECT_LE(worst_d, 1e-6);
  EXPECT_LE(worst_load, 2e-5);
}

// The bin index of a non-uniform axis (AxisView::index, what the estimator's model sets) must
// find the cell the node compares find — the last node ≤ x — everywhere: inside cells, at the
// nodes and a hair either side of them, at the bins' edges and a hair below them (where the
// bin of x rounds). Second formulation: the same samples without the index, bit for bit.
TEST(RingTables, AxisIndexFindsTheSameCellsAsTheNodeSearch) {
  const m::RingTablesView t = tables().view();
  std::mt19937_64 rng = ringguard::test::test_rng();
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int checked = 0, indexed_axes = 0;
  for (const m::FaceTableView* f : {&t.upstroke, &t.downstroke}) {
    m::FaceTableView fast = *f;
    m::AxisView* ax[4] = {&fast.film, &fast.supply, &fast.gas, &fast.squeeze};
    std::vector<m::AxisLookup> lookup;
    lookup.reserve(4);
    for (int a = 0; a < 4; ++a) {
      lookup.emplace_back(*ax[a]).attach(*ax[a]);
      EXPECT_EQ(lookup[a].index.empty(), ax[a]->uniform || ax[a]->nodes.size() < 2) << a;
      if (!lookup[a].index.empty()) ++indexed_axes;
    }
    for (int a = 2; a < 4; ++a) {  // G and Ŝ: the cubic axes
      const std::span<const double> v = ax[a]->nodes;
      std::vector<double> xs;
      for (const double node : v) {
        xs.push_back(node);
        xs.push_back(std::nextafter(node, -INFINITY));
        xs.push_back(std::nextafter(node, INFINITY));
      }
      for (std::size_t b = 0; b < lookup[a].index.size(); ++b) {
        const double edge = v.front() + static_cast<double>(b) / lookup[a].index_scale;
        xs.push_back(edge);
        xs.push_back(std::nextafter(edge, -INFINITY));
      }
      for (int k = 0; k < 2000; ++k) xs.push_back(v.front() + u01(rng) * (v.back() - v.front()));
      for (const double x : xs) {
        double at[4] = {0.3 * (f->film.nodes.front() + f->film.nodes.back()), 0.37, 0.21, -0.13};
        at[a] = x;
        const m::FaceSample ref = m::sample_face(*f, at[0], at[1], at[2], at[3]);
        const m::FaceSample got = m::sample_face(fast, at[0], at[1], at[2], at[3]);
        bool same = true;
        for (int q = 0; q < m::kFaceQuantities; ++q) {
          same = same && ref.q[q] == got.q[q] && ref.d_dX[q] == got.d_dX[q] &&
                 ref.d_deta[q] == got.d_deta[q] && ref.d_dG[q] == got.d_dG[q] &&
                 ref.d_dS[q] == got.d_dS[q];
        }
        const m::ColumnSample cref = m::sample_column(*f, f->flooded_inlet, at[0], at[2], at[3]);
        const m::ColumnSample cgot =
            m::sample_column(fast, fast.flooded_inlet, at[0], at[2], at[3]);
        same = same && cref.value == cgot.value && cref.d_dG == cgot.d_dG && cref.d_dS == cgot.d_dS;
        EXPECT_TRUE(same) << "axis " << a << " at " << x;
        ++checked;
      }
    }
  }
  EXPECT_EQ(indexed_axes, 4);  // G and Ŝ of both faces are non-uniform (cubic)
  std::printf("axis index: %d lookups identical to the node search\n", checked);
}

// Closed form: a parabolic film h = h₀ + αx² over |x| ≤ b/2 (α = 4δ/b²) approaching at ḣ < 0
// with p = 0 at both edges carries, from h³p' = 12μḣx,
//   W = (3μ|ḣ|/α)·[L/(h₀h_e) + atan(L√(α/h₀))/(h₀√(h₀α)) − b/h_e²],  L = b/2, h_e = h₀ + δ.
double squeeze_load(double mu, double hdot, double h0, double delta, double b) {
  const double alpha = 4.0 * delta / (b * b), L = 0.5 * b, he = h0 + delta;
  return 3.0 * mu * std::abs(hdot) / alpha *
         (L / (h0 * he) + std::atan(L * std::sqrt(alpha / h0)) / (h0 * std::sqrt(h0 * alpha)) -
          b / (he * he));
}

TEST(RingTables, PureSqueezeMatchesParabolicClosedForm) {
  m::EngineConfig cfg = coarse();
  const m::RingTablesView t = tables().view();
  m::SectionInputs in = o::section_inputs(cfg);
  m::RingSectionSolver solver;
  m::SectionResult res;
  for (const double h : {4e-6, 8e-6, 15e-6}) {  // h/σ = 20 … 75: flow factors within 0.5 % of 1
    for (const double hdot : {-1e-4, -1e-3, -1e-2}) {
      const double w = squeeze_load(0.02, hdot, h, cfg.ring.crown_height_m, cfg.ring.axial_width_m);
      in.ring_velocity_m_per_s = 0.0;
      in.viscosity_Pa_s = 0.02;
      in.squeeze_rate_m_per_s = hdot;
      (void)solver.solve_film(in, h, res);
      m::NodeConditions c;
      c.viscosity_Pa_s = 0.02;
      c.squeeze_rate_m_per_s = hdot;
      const auto s = m::reduced_section(t, c, h);
      std::printf(
          "squeeze h = %.0f µm ḣ = %.0e: closed form %.4g N/m, section %+.3f %%, "
          "tables %+.3f %%\n",
          h * 1e6, hdot, w, 100 * (res.load_hydro_N_per_m / w - 1),
          100 * (s.load_hydro_N_per_m / w - 1));
      EXPECT_NEAR(res.load_hydro_N_per_m / w, 1.0, 0.02);
      EXPECT_NEAR(s.load_hydro_N_per_m / w, 1.0, 0.02);
      // Separating: the clipped (half-Sommerfeld) film carries nothing.
      c.squeeze_rate_m_per_s = -hdot;
      EXPECT_LE(std::abs(m::reduced_section(t, c, h).load_hydro_N_per_m), 1e-3 * w);
    }
  }
}

TEST(RingTables, PropertyTablesMatchTheLaws) {
  const m::EngineConfig cfg = coarse();
  const m::RingTablesView t = tables().view();
  double worst_mu = 0.0, worst_evap = 0.0, worst_asp = 0.0;
  const m::Antoine ant = m::antoine_constants(cfg.oil.species);
  const auto& bore = cfg.bore;
  const double h_d =
      m::mass_transfer_coefficient_m_per_s({bore.gas_htc_W_per_m2K, bore.gas_density_kg_per_m3,
                                            bore.gas_cp_J_per_kgK, bore.gas_lewis_number});
  for (double T = 260.25; T < 700.0; T += 7.3) {
    const double mu = m::viscosity(cfg.oil.lubricant, T).dynamic_Pa_s;
    worst_mu = std::max(worst_mu, std::abs(m::sample_uniform(t.viscosity, T).value / mu - 1));
    const double r =
        m::evaporation_rate(ant, h_d, T, cfg.oil.lubricant.density_kg_per_m3).film_rate_m_per_s;
    worst_evap = std::max(worst_evap, std::abs(m::sample_uniform(t.evaporation, T).value / r - 1));
  }
  m::SectionInputs in = o::section_inputs(cfg);
  in.ring_velocity_m_per_s = -1.0;
  in.viscosity_Pa_s = 0.01;
  m::RingSectionSolver solver;
  for (double lambda = 0.1 + 1.0 / 64; lambda < 6.0; lambda += 0.137) {
    m::FilmEvaluation e;
    ASSERT_TRUE(solver.evaluate(in, lambda * t.sigma_m, 0.0, e));
    const double fa = m::asperity_load(t, lambda * t.sigma_m).value;
    worst_asp = std::max(worst_asp, std::abs(fa / e.load_asperity_N_per_m - 1));
  }
  std::printf(
      "1-D tables, worst relative error: viscosity %.2e, evaporation %.2e, asperity "
      "%.2e\n",
      worst_mu, worst_evap, worst_asp);
  EXPECT_LE(worst_mu, 1e-4);
  EXPECT_LE(worst_evap, 1e-3);
  EXPECT_LE(worst_asp, 1e-3);
}

TEST(RingTables, GenerationIsIndependentOfThreadCount) {
  o::RingTableGrid g;  // small grid: the determinism question does not need the full one
  g.film_nodes = 12;
  g.supply_nodes = 5;
  g.gas_intervals = 3;
  g.squeeze_intervals = 2;
  const m::RingTables one = o::generate_ring_tables(coarse(), g, {}, 1);
  std::size_t calls = 0, last = 0;
  const m::RingTables two = o::generate_ring_tables(
      coarse(), g, [&](const o::RingTableProgress& p) { ++calls, last = p.done; }, 2);
  ASSERT_EQ(one.upstroke.values.size(), two.upstroke.values.size());
  EXPECT_TRUE(one.upstroke.values == two.upstroke.values);
  EXPECT_TRUE(one.downstroke.values == two.downstroke.values);
  EXPECT_GT(calls, 0u);
  EXPECT_EQ(last, (one.upstroke.values.size() + one.downstroke.values.size()) / m::kFaceQuantities);
}

// The estimator at a dead centre of a motionless engine (U = 0, no gas): every node squeezes
// down under F_R = p_e·b. Independent: backward Euler on the closed-form squeeze film,
// μ(h_n − h_{n+1})/Δt·Ψ(h_{n+1}) = F_R with W = μ|ḣ|Ψ(h), solved by bisection.
TEST(RingEstimator, ImplicitSqueezeMatchesClosedFormBackwardEuler) {
  const m::EngineConfig cfg = coarse();
  const m::RingTablesView t = tables().view();
  const m::RingEstimatorData data = o::make_ring_estimator_data(cfg);
  const m::RingEstimatorModel model(t, data.view());
  m::RingEstimator est(model);
  const int n = data.geometry.nodes;
  const double temp = 343.15;
  const double mu = m::viscosity(cfg.oil.lubricant, temp).dynamic_Pa_s;
  const double f_r = data.geometry.elastic_pressure_Pa * data.geometry.ring_width_m;
  const double delta = cfg.ring.crown_height_m, b = cfg.ring.axial_width_m;
  std::vector<double> h0(n, 20e-6), film_t(n, temp);
  ASSERT_TRUE(est.set_film(h0));
  m::RingEstimatorInputs in;
  in.speed_rpm = 0.0;
  in.crank_deg = 0.0;
  in.cylinder_pressure_Pa = in.back_pressure_Pa = data.geometry.ambient_pressure_Pa;
  in.film_temperature_K = film_t;
  double h_ref = 20e-6, worst = 0.0;
  for (const double dt : {1e-4, 1e-3}) {
    for (int s = 0; s < 40; ++s) {
      in.time_step_s = dt;
      const auto st = est.step(in);
      ASSERT_NE(st, m::EstimatorStatus::kInvalidInput);
      double lo = 0.2 * h_ref, hi = h_ref;  // backward Euler with the closed form
      for (int it = 0; it < 200; ++it) {
        const double mid = 0.5 * (lo + hi);
        const double w = squeeze_load(mu, (mid - h_ref) / dt, mid, delta, b);
        (w > f_r ? lo : hi) = mid;
      }
      const double h_prev = h_ref;
      h_ref = 0.5 * (lo + hi);
      const double h = est.h_min_m()[0];
      worst = std::max(worst, std::abs(h / h_ref - 1));
      EXPECT_LT(h, h_prev * (1.0 + 1e-9)) << "monotone approach";
      EXPECT_GT(h, 0.0);
      for (int i = 1; i < n; ++i) EXPECT_NEAR(est.h_min_m()[i] / h, 1.0, 1e-6);
      if (h_ref < 5e-6) break;  // beyond: the flow factors and asperities enter
    }
  }
  std::printf("implicit squeeze vs closed-form backward Euler: worst film error %.3f %%\n",
              100 * worst);
  EXPECT_LE(worst, 0.02);
}

// Stability at the dead centres for steps up to 1 ms: a sliding engine stepped at 1 ms has
// no film oscillation from step to step (the film's second difference changes sign at most
// where the kinematics do) and stays finite and positive.
TEST(RingEstimator, StableAtOneMillisecondSteps) {
  const m::EngineConfig cfg = coarse();
  const m::RingTablesView t = tables().view();
  const m::RingEstimatorData data = o::make_ring_estimator_data(cfg);
  const m::RingEstimatorModel model(t, data.view());
  m::RingEstimator est(model);
  const int n = data.geometry.nodes;
  std::vector<double> film_t(n, 343.15), hist;
  m::RingEstimatorInputs in;
  in.time_step_s = 1e-3;
  in.speed_rpm = 1500.0;
  in.film_temperature_K = film_t;
  const double deg_per_step = 6.0 * in.speed_rpm * in.time_step_s;  // 9°
  int bad = 0;
  for (int s = 0; s < 3 * 80; ++s) {
    in.crank_deg = s * deg_per_step;
    in.cylinder_pressure_Pa = m::modelled_cylinder_pressure_Pa(cfg, in.crank_deg);
    in.back_pressure_Pa = in.cylinder_pressure_Pa;
    const auto st = est.step(in);
    ASSERT_NE(st, m::EstimatorStatus::kInvalidInput);
    bad += st == m::EstimatorStatus::kNotConverged;
    const double h = est.h_min_m()[0];
    ASSERT_TRUE(std::isfinite(h) && h > 0.0) << s;
    hist.push_back(h);
  }
  // Step-to-step oscillation: consecutive differences alternating in sign three times in a row.
  int zigzag = 0;
  for (std::size_t k = 3; k < hist.size(); ++k) {
    const double d1 = hist[k - 2] - hist[k - 3], d2 = hist[k - 1] - hist[k - 2],
                 d3 = hist[k] - hist[k - 1];
    if (d1 * d2 < 0.0 && d2 * d3 < 0.0 &&
        std::min({std::abs(d1), std::abs(d2), std::abs(d3)}) > 1e-3 * hist[k]) {
      ++zigzag;
    }
  }
  std::printf("1 ms steps: %d zig-zags, %d not converged\n", zigzag, bad);
  EXPECT_EQ(zigzag, 0);
}

TEST(RingEstimator, StepDoesNotAllocate) {
  const m::EngineConfig cfg = coarse();
  const m::RingTablesView t = tables().view();
  const m::RingEstimatorData data = o::make_ring_estimator_data(cfg);
  const m::RingEstimatorModel model(t, data.view());
  m::RingEstimator est(model);
  const int n = data.geometry.nodes;
  std::vector<double> film_t(n, 343.15), bore_t(static_cast<std::size_t>(n) * 60, 350.0),
      supply(n, 1e-6);
  m::RingEstimatorInputs in;
  in.time_step_s = 1e-4;
  in.speed_rpm = 1500.0;
  in.film_temperature_K = film_t;
  in.bore_temperature_K = bore_t;
  for (int s = 0; s < 800; ++s) {
    in.crank_deg = s * 0.9;
    in.cylinder_pressure_Pa = m::modelled_cylinder_pressure_Pa(cfg, in.crank_deg);
    in.back_pressure_Pa = in.cylinder_pressure_Pa;
    in.supplied_film_m = (s / 200) % 2 == 0 ? std::span<const double>() : supply;
    m::EstimatorStatus st{};
    EXPECT_NO_ALLOCATION(st = est.step(in));
    ASSERT_NE(st, m::EstimatorStatus::kInvalidInput);
  }
  EXPECT_NO_ALLOCATION((void)est.set_bore_temperature(bore_t));
}

TEST(RingEstimator, RejectsBadInputsWithoutAdvancing) {
  const m::EngineConfig cfg = coarse();
  const m::RingTablesView t = tables().view();
  const m::RingEstimatorData data = o::make_ring_estimator_data(cfg);
  const m::RingEstimatorModel model(t, data.view());
  m::RingEstimator est(model);
  const int n = data.geometry.nodes;
  std::vector<double> film_t(n, 343.15), short_t(n - 1, 343.15);
  m::RingEstimatorInputs in;
  in.film_temperature_K = film_t;
  ASSERT_NE(est.step(in), m::EstimatorStatus::kInvalidInput);
  const double h = est.h_min_m()[0], z = est.ring_z_m();
  in.crank_deg = 30.0;
  m::RingEstimatorInputs bad = in;
  bad.time_step_s = 0.0;
  EXPECT_EQ(est.step(bad), m::EstimatorStatus::kInvalidInput);
  bad = in;
  bad.cylinder_pressure_Pa = NAN;
  EXPECT_EQ(est.step(bad), m::EstimatorStatus::kInvalidInput);
  bad = in;
  bad.film_temperature_K = short_t;
  EXPECT_EQ(est.step(bad), m::EstimatorStatus::kInvalidInput);
  EXPECT_EQ(est.h_min_m()[0], h);
  EXPECT_EQ(est.ring_z_m(), z);
  // Construction-time checks name the field.
  m::RingEstimatorData broken = data;
  broken.compliance_m_per_N_per_m.pop_back();
  const m::RingEstimatorModel bad_model(t, broken.view());
  EXPECT_FALSE(bad_model.ok());
  EXPECT_NE(bad_model.error().find("compliance"), std::string::npos) << bad_model.error();
  m::RingEstimator bad_est(bad_model);
  EXPECT_EQ(bad_est.step(in), m::EstimatorStatus::kInvalidInput);
  m::RingEstimatorSettings no_coupling;  // the carried reaction would drift (ring_estimator.cpp)
  no_coupling.max_coupling_iterations = 0;
  const m::RingEstimatorModel drifting(t, data.view(), no_coupling);
  EXPECT_FALSE(drifting.ok());
  EXPECT_NE(drifting.error().find("max_coupling_iterations"), std::string::npos)
      << drifting.error();
  EXPECT_TRUE(model.ok()) << model.error();
}

}  // namespace
