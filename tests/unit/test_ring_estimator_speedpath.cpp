// The reduced ring estimator's fast paths (issue 6, speed): the section's output derivatives,
// along which the estimator moves an evaluation instead of repeating it, agree with finite
// differences; the supply-regime boundary functions the local solve steps onto
// (w = 1/ψ and ψ_det) carry derivatives that agree with finite differences; a cycle needs few
// section evaluations per node, on its starved upstrokes too; and the per-node viscosity
// lookup follows a film temperature that changes between steps; the local solve's starting
// film is the quadratic through the last three; the batched evaluation gives
// every node what a single one gives it. Conditions as the benchmark's
// (bench_ring_estimator.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <initializer_list>
#include <numeric>
#include <random>
#include <vector>

#include "ring_test_config.hpp"
#include "ringguard/models/cylinder_pressure.hpp"
#include "ringguard/models/ring_estimator.hpp"
#include "ringguard/models/ring_tables.hpp"
#include "ringguard/offline/cycle.hpp"
#include "ringguard/offline/ring_tables.hpp"
#include "rng.hpp"

namespace {

namespace m = ringguard::models;
namespace o = ringguard::offline;

struct Rig {
  m::EngineConfig cfg = ringguard::test::estimator_bench_config();
  m::RingTables tables;
  m::RingEstimatorData data;
  Rig() {
    tables = o::generate_ring_tables(cfg);
    data = o::make_ring_estimator_data(cfg);
  }
};

const Rig& rig() {
  static const Rig r;
  return r;
}

// The benchmark's steps: 10 kHz at 1500 rpm (at_crank() sets the angle and its pressures).
m::RingEstimatorInputs bench_inputs() {
  m::RingEstimatorInputs in;
  in.time_step_s = 1e-4;
  in.speed_rpm = 1500.0;
  return in;
}

// The crank angle and the modelled cylinder pressure there, on the ring's back too.
void at_crank(m::RingEstimatorInputs& in, double crank_deg) {
  in.crank_deg = crank_deg;
  in.cylinder_pressure_Pa = in.back_pressure_Pa =
      m::modelled_cylinder_pressure_Pa(rig().cfg, crank_deg);
}

// Every node condition of the sweeps (velocity × cylinder gauge × supply × previous film, the
// implicit squeeze at 10 kHz) and 201 films from just above σ to 41σ: fn(c, h); stops at the
// first fatal failure.
template <class Fn>
void sweep(std::initializer_list<double> velocities, std::initializer_list<double> supplies,
           Fn&& fn) {
  const double sigma = rig().tables.sigma_m;
  for (const double v : velocities) {
    for (const double p : {0.0, 2e4, 3e5}) {
      for (const double supply : supplies) {
        for (const double h_prev_over_sigma : {1.5, 3.0, 8.0}) {
          m::NodeConditions c;
          c.ring_velocity_m_per_s = v;
          c.viscosity_Pa_s = 0.008;
          c.pressure_top_Pa = p;
          c.supplied_film_m = supply;
          c.previous_h_min_m = h_prev_over_sigma * sigma;
          c.time_step_s = 1e-4;
          for (int k = 0; k <= 200; ++k) {
            fn(c, sigma * (1.0 + 1e-3 * std::pow(4e4, k / 200.0)));
            if (::testing::Test::HasFatalFailure()) return;
          }
        }
      }
    }
  }
}

// The estimator moves a section evaluation along its tangents instead of evaluating again
// (ring_estimator.cpp extrapolated(): the loads, friction, x₁ and the film left): the
// h-derivatives reduced_section reports must be those of the values it reports. Checked
// against finite differences (10⁻³ (h − σ), a step of 10⁻³ in the film coordinate X: the face
// values are single precision) over flooded and starved films on both strokes, tallied apart
// and only where the output varies; the tables are multilinear, so a difference that
// straddles a cell edge differs — at most 1 % of the points may (2 % of the starved ones). An
// output held constant (x₁ at a clamp, no attached film — detached or h ≤ σ —, no sliding at U = 0)
// must report a zero derivative.
TEST(RingEstimatorSpeedPath, OutputDerivativesMatchFiniteDifferences) {
  const m::RingTablesView t = rig().tables.view();
  struct Output {
    const char* name;
    double m::ReducedSection::*value;
    double m::ReducedSection::*derivative;
    int checked[2] = {0, 0}, bad[2] = {0, 0};  // [flooded, starved]
  };
  Output outputs[] = {
      {"load", nullptr, &m::ReducedSection::d_load_d_h},
      {"asperity", &m::ReducedSection::load_asperity_N_per_m, &m::ReducedSection::d_asperity_d_h},
      {"friction", &m::ReducedSection::friction_viscous_N_per_m,
       &m::ReducedSection::d_friction_d_h},
      {"x1", &m::ReducedSection::x1_over_b, &m::ReducedSection::d_x1_d_h},
      {"film left", &m::ReducedSection::film_left_m, &m::ReducedSection::d_film_left_d_h},
  };
  int constant_outputs = 0;
  sweep({-6.0, -1.5, -0.3, -0.05, 0.0, 0.05, 1.5, 6.0}, {0.05e-6, 0.3e-6, 1.0e-6},
        [&](const m::NodeConditions& c, double h) {
          const m::ReducedSection s = m::reduced_section(t, c, h);
          // Where an output is held constant its derivative is 0: no attached film (detached,
          // or h ≤ σ just below the sweep's films), no sliding (friction, film left), x₁ at
          // a clamp.
          const m::ReducedSection below = m::reduced_section(t, c, 0.99 * t.sigma_m);
          for (const m::ReducedSection* r : {&s, &below}) {
            if (r->detached || r->x1_over_b == 0.0 || r->x1_over_b == 1.0) {
              ASSERT_EQ(r->d_x1_d_h, 0.0) << c.ring_velocity_m_per_s << " " << h;
              ++constant_outputs;
            }
            if (r->detached || r == &below || c.ring_velocity_m_per_s == 0.0) {
              ASSERT_EQ(r->d_friction_d_h, 0.0) << c.ring_velocity_m_per_s << " " << h;
              ASSERT_EQ(r->d_film_left_d_h, 0.0) << c.ring_velocity_m_per_s << " " << h;
              ++constant_outputs;
            }
          }
          // Not within 5 % of σ: there the face values (single precision) change over a step
          // by little more than their rounding (the face test checks the partials themselves).
          if (h < 1.05 * t.sigma_m) return;
          const double dh = 1e-3 * (h - t.sigma_m);  // X = ln(h/σ − 1) moves by 10⁻³
          const m::ReducedSection lo = m::reduced_section(t, c, h - dh);
          const m::ReducedSection hi = m::reduced_section(t, c, h + dh);
          if (s.detached || lo.detached || hi.detached) return;  // the jump itself
          const int starved = s.supply_limited && s.supply_w > 1.0 ? 1 : 0;
          for (Output& o : outputs) {
            auto value = [&](const m::ReducedSection& r) {
              return o.value ? r.*o.value : r.load_hydro_N_per_m + r.load_asperity_N_per_m;
            };
            const double d = s.*o.derivative;
            if (d == 0.0 && value(lo) == value(hi)) continue;  // held: checked above
            // The central difference, or a one-sided one where a cell edge or the squeeze
            // kink inside one of the two intervals spoils that one (and the central). 1 % of
            // the larger magnitude, or 2·10⁻² in d ln(value)/d ln h: over the estimator's
            // 10⁻³ h band, 2·10⁻⁵ of the value. (The film left's derivative is often a
            // near-cancellation of f_q' L and f_q L', each ~50× the sum, and single-precision
            // face values make the difference that noisy.)
            auto agrees = [&](double fd) {
              return std::abs(d - fd) <=
                     1e-2 * std::max(std::abs(d), std::abs(fd)) + 2e-2 * std::abs(value(s)) / h;
            };
            ++o.checked[starved];
            if (!agrees((value(hi) - value(lo)) / (2.0 * dh)) &&
                !agrees((value(hi) - value(s)) / dh) && !agrees((value(s) - value(lo)) / dh)) {
              ++o.bad[starved];
            }
          }
        });
  EXPECT_GT(constant_outputs, 1000);
  for (const Output& o : outputs) {
    std::printf(
        "%-9s derivative vs finite differences: flooded %d of %d points differ, starved "
        "%d of %d\n",
        o.name, o.bad[0], o.checked[0], o.bad[1], o.checked[1]);
    // x₁ varies on starved films only.
    const bool starved_only = o.value == &m::ReducedSection::x1_over_b;
    ASSERT_GT(o.checked[1], 300) << o.name << " starved";
    if (!starved_only) {
      ASSERT_GT(o.checked[0], 300) << o.name << " flooded";
    }
    for (int k = 0; k < 2; ++k) {  // starved: η moves ~10²× faster, crossing more cell edges
      EXPECT_LE(o.bad[k], o.checked[k] / (k == 0 ? 100 : 50))
          << o.name << ": " << o.bad[k] << " of " << o.checked[k] << (k ? " starved" : " flooded");
    }
  }
}

// The estimator evaluates the nodes of a pass or a round together (reduced_sections: phase by
// phase over batches, ring_tables.cpp). Every node must get exactly what reduced_section gives
// it alone — bit for bit, every field — whatever the other nodes of its batch are, and nodes
// not listed must be left alone. Checked on the sweep's conditions and films in a shuffled
// order (batches mixing both strokes, flooded, starved and detached films, films at and below σ)
// with hand-made nodes among them — explicit squeeze, the gas alone (U = 0, ḣ = 0), an infinite
// supply, no source at all —, every other node listed, over batch boundaries.
TEST(RingEstimatorSpeedPath, BatchedEvaluationsMatchSingleOnesBitForBit) {
  const m::RingTablesView t = rig().tables.view();
  std::vector<m::NodeConditions> c;
  std::vector<double> h;
  sweep({-6.0, -0.3, 0.0, 1.5}, {0.0, 0.05e-6, 1.0e-6},
        [&](const m::NodeConditions& ci, double hi) {
          c.push_back(ci);
          h.push_back(hi);
          if (c.size() % 50 == 0) {  // some films at and below σ too
            c.push_back(ci);
            h.push_back((c.size() % 100 == 0 ? 0.9 : 1.0) * t.sigma_m);
          }
        });
  // Hand-made nodes for the branches the sweep lacks, placed where they are listed.
  std::vector<m::NodeConditions> special_c;
  std::vector<double> special_h;
  for (const double rate : {-1e-3, 0.0, 2e-4}) {  // explicit squeeze (the first step's)
    for (const double v : {-2.0, 0.0, 2.0}) {
      m::NodeConditions e;
      e.ring_velocity_m_per_s = v;
      e.pressure_top_Pa = 2e4;
      e.supplied_film_m = v < 0.0 ? 0.3e-6 : 0.0;
      e.squeeze_rate_m_per_s = rate;
      for (const double x : {1.2, 2.0, 5.0}) {
        special_c.push_back(e);
        special_h.push_back(x * t.sigma_m);
      }
    }
  }
  m::NodeConditions gas_only;  // U = 0, ḣ = 0: the gas alone (a + |c| = 0, N > 0)
  gas_only.ring_velocity_m_per_s = 0.0;
  gas_only.pressure_top_Pa = 3e5;
  gas_only.previous_h_min_m = 2.0 * t.sigma_m;
  gas_only.time_step_s = 1e-4;
  special_c.push_back(gas_only);
  special_h.push_back(2.0 * t.sigma_m);
  m::NodeConditions unlimited = gas_only;  // an infinite supply: flooded
  unlimited.ring_velocity_m_per_s = -3.0;
  unlimited.supplied_film_m = INFINITY;
  special_c.push_back(unlimited);
  special_h.push_back(2.1 * t.sigma_m);
  m::NodeConditions none = gas_only;  // no source: U = 0, p = 0, ḣ = 0
  none.pressure_top_Pa = 0.0;
  special_c.push_back(none);
  special_h.push_back(2.0 * t.sigma_m);
  std::vector<std::size_t> order(c.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::mt19937_64 rng = ringguard::test::test_rng();
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<m::NodeConditions> cs;
  std::vector<double> hs;
  std::size_t next = 0;
  for (std::size_t j = 0; j < special_c.size(); ++j) {  // even places: listed
    cs.push_back(special_c[j]);
    hs.push_back(special_h[j]);
    cs.push_back(c[order[next]]);
    hs.push_back(h[order[next]]);
    ++next;
  }
  for (; next < order.size(); ++next) {
    cs.push_back(c[order[next]]);
    hs.push_back(h[order[next]]);
  }
  const std::size_t n = cs.size();
  std::vector<int> listed;
  for (std::size_t i = 0; i < n; i += 2) listed.push_back(static_cast<int>(i));
  m::ReducedSection untouched;
  untouched.load_hydro_N_per_m = -12345.0;
  std::vector<m::ReducedSection> got(n, untouched);
  m::reduced_sections(t, cs, hs, got, listed);
  // upstroke, downstroke, starved, detached, h ≤ σ, no source, explicit squeeze, gas alone,
  // infinite supply
  int kinds[9] = {};
  for (std::size_t i = 0; i < n; ++i) {
    const m::ReducedSection& g = got[i];
    if (i % 2 == 1) {
      ASSERT_EQ(g.load_hydro_N_per_m, -12345.0) << "node " << i << " was not listed";
      continue;
    }
    const m::ReducedSection r = m::reduced_section(t, cs[i], hs[i]);
    const double* dr[] = {&r.load_hydro_N_per_m,
                          &r.load_asperity_N_per_m,
                          &r.d_load_d_h,
                          &r.d_asperity_d_h,
                          &r.friction_viscous_N_per_m,
                          &r.x1_over_b,
                          &r.film_left_m,
                          &r.d_friction_d_h,
                          &r.d_x1_d_h,
                          &r.d_film_left_d_h,
                          &r.supply_w,
                          &r.d_supply_w_d_h,
                          &r.detach_psi,
                          &r.d_detach_psi_d_h};
    const double* dg[] = {&g.load_hydro_N_per_m,
                          &g.load_asperity_N_per_m,
                          &g.d_load_d_h,
                          &g.d_asperity_d_h,
                          &g.friction_viscous_N_per_m,
                          &g.x1_over_b,
                          &g.film_left_m,
                          &g.d_friction_d_h,
                          &g.d_x1_d_h,
                          &g.d_film_left_d_h,
                          &g.supply_w,
                          &g.d_supply_w_d_h,
                          &g.detach_psi,
                          &g.d_detach_psi_d_h};
    for (std::size_t f = 0; f < std::size(dr); ++f) {
      // Bit for bit (NaN included): the same operations in the same order.
      ASSERT_EQ(std::memcmp(dr[f], dg[f], sizeof(double)), 0)
          << "node " << i << " field " << f << ": " << *dr[f] << " vs " << *dg[f];
    }
    ASSERT_EQ(r.out_of_range, g.out_of_range) << i;
    ASSERT_EQ(r.detached, g.detached) << i;
    ASSERT_EQ(r.supply_limited, g.supply_limited) << i;
    kinds[cs[i].ring_velocity_m_per_s > 0.0 ? 1 : 0]++;
    if (r.supply_limited && r.supply_w > 1.0) ++kinds[2];
    if (r.detached) ++kinds[3];
    if (hs[i] <= t.sigma_m) ++kinds[4];
    if (cs[i].ring_velocity_m_per_s == 0.0 && cs[i].pressure_top_Pa == 0.0 &&
        hs[i] == cs[i].previous_h_min_m) {
      ++kinds[5];
    }
    if (cs[i].time_step_s == 0.0) ++kinds[6];
    if (cs[i].ring_velocity_m_per_s == 0.0 && cs[i].pressure_top_Pa > 0.0 &&
        hs[i] == cs[i].previous_h_min_m && cs[i].time_step_s > 0.0) {
      ++kinds[7];
    }
    if (std::isinf(cs[i].supplied_film_m)) ++kinds[8];
  }
  std::printf(
      "batched: %zu nodes listed of %zu (up %d, down %d, starved %d, detached %d, "
      "h <= sigma %d, no source %d, explicit squeeze %d, gas alone %d, infinite supply %d)\n",
      listed.size(), n, kinds[0], kinds[1], kinds[2], kinds[3], kinds[4], kinds[5], kinds[6],
      kinds[7], kinds[8]);
  for (const int k : kinds) EXPECT_GT(k, 0);  // every branch of the evaluation was in a batch
}

// The local solve steps onto the flooded→starved boundary w = 1 and the detachment boundary
// ψ_det·w = 1 along their tangents (ring_estimator.cpp across_boundary): the derivatives
// reduced_section reports must be those of the values it reports. Checked against forward
// differences (step 10⁻⁷ h) on starved upstrokes; the tables are multilinear, so a difference
// that straddles a cell edge differs — at most a few per cent of the points may.
TEST(RingEstimatorSpeedPath, SupplyBoundaryDerivativesMatchFiniteDifferences) {
  const m::RingTablesView t = rig().tables.view();
  int checked_w = 0, bad_w = 0, checked_pd = 0, bad_pd = 0, regions[3] = {0, 0, 0};
  auto close = [](double a, double b) {
    return std::abs(a - b) <= 1e-3 * std::max(std::abs(a), std::abs(b)) + 1e-300;
  };
  sweep({-6.0, -1.5, -0.3, -0.05}, {1e-12, 0.05e-6, 0.3e-6, 1.0e-6},
        [&](const m::NodeConditions& c, double h) {
          const double dh = 1e-7 * h;
          const m::ReducedSection a = m::reduced_section(t, c, h);
          const m::ReducedSection b = m::reduced_section(t, c, h + dh);
          if (!a.supply_limited || !b.supply_limited) return;
          const double w = a.supply_w;
          regions[w <= 1.0 ? 0 : (a.detached ? 2 : 1)] += 1;
          // The regime the flags say is the one the boundary functions say.
          ASSERT_EQ(a.detached, w > 1.0 && a.detach_psi * w > 1.0)
              << c.ring_velocity_m_per_s << " " << h;
          ++checked_w;
          if (!close(a.d_supply_w_d_h, (b.supply_w - w) / dh)) ++bad_w;
          if (w > 1.0 && b.supply_w > 1.0) {
            ++checked_pd;
            if (!close(a.d_detach_psi_d_h, (b.detach_psi - a.detach_psi) / dh)) ++bad_pd;
          }
        });
  EXPECT_GT(regions[0], 0);  // the sweep reaches flooded, starved and detached films
  EXPECT_GT(regions[1], 0);
  EXPECT_GT(regions[2], 0);
  ASSERT_GT(checked_w, 1000);
  ASSERT_GT(checked_pd, 200);
  EXPECT_LE(bad_w, checked_w / 50) << bad_w << " of " << checked_w;
  EXPECT_LE(bad_pd, checked_pd / 50) << bad_pd << " of " << checked_pd;
}

// The local solve starts from the quadratic through the last three films: a film that moves as
// a quadratic in time (constant steps) is predicted exactly, a line with two films of history,
// the last film with one; the prediction stays within ×[1/2, 2] of the last film (a thinning
// film's quadratic may pass through zero).
TEST(RingEstimatorSpeedPath, StartingFilmIsTheQuadraticThroughTheLastThree) {
  for (const double c2 : {0.0, 3e-3, -2e-3}) {
    for (const double c1 : {0.0, 1e-2, -1.5e-2}) {
      auto h = [&](double k) { return 2e-6 * (1.0 + c1 * k + c2 * k * k); };  // step k (m)
      // Predicting step 3 from steps 2, 1, 0.
      EXPECT_NEAR(m::predicted_film_m(h(2), h(1), h(0), 3), h(3), 1e-15 * h(3)) << c1 << c2;
      EXPECT_NEAR(m::predicted_film_m(h(2), h(1), h(0), 2), 2.0 * h(2) - h(1), 1e-15 * h(3));
      EXPECT_EQ(m::predicted_film_m(h(2), h(1), h(0), 1), h(2));
      EXPECT_EQ(m::predicted_film_m(h(2), h(1), h(0), 0), h(2));
      if (c2 == 0.0) {
        EXPECT_NEAR(m::predicted_film_m(h(2), h(1), h(0), 2), h(3), 1e-15 * h(3));
      }
    }
  }
  // Clamped: a collapse (quadratic below zero) and a jump.
  EXPECT_EQ(m::predicted_film_m(1e-6, 2e-6, 1e-6, 3), 0.5e-6);  // 3(1 − 2) + 1 = −2 µm
  EXPECT_EQ(m::predicted_film_m(4e-6, 1e-6, 0.5e-6, 3), 8e-6);  // 3(4 − 1) + 0.5 = 9.5 µm
}

// … and the estimator starts every node's local solve there: from its own last three films, with
// the history counted from the start, from reset_film() and from set_film() (which counts as
// one film). Over a cycle's first 400 steps, set_film at step 150 and reset_film at step 300.
TEST(RingEstimatorSpeedPath, EstimatorStartsFromThePredictedFilm) {
  const Rig& r = rig();
  const m::RingEstimatorModel model(r.tables.view(), r.data.view());
  ASSERT_TRUE(model.ok()) << model.error();
  m::RingEstimator est(model);
  const int n = model.nodes();
  const std::vector<double> film_t(static_cast<std::size_t>(n), 343.15);
  m::RingEstimatorInputs in = bench_inputs();
  in.film_temperature_K = film_t;
  std::vector<std::vector<double>> h;  // the films of the current history, oldest first
  int history = 0, checked = 0;
  for (int k = 0; k < 400; ++k) {
    if (k == 150) {
      std::vector<double> f(est.h_min_m().begin(), est.h_min_m().end());
      for (double& x : f) x *= 1.01;
      ASSERT_TRUE(est.set_film(f));
      h = {f};
      history = 1;
    }
    if (k == 300) {
      est.reset_film();
      h.clear();
      history = 0;
    }
    at_crank(in, k * 6.0 * in.speed_rpm * in.time_step_s);
    ASSERT_NE(est.step(in), m::EstimatorStatus::kInvalidInput);
    if (history > 0) {  // the first step after a start starts uncoupled from its own solve
      const std::size_t j = h.size();
      for (int i = 0; i < n; ++i) {
        const double h1 = h[j - 1][i];
        const double h2 = j >= 2 ? h[j - 2][i] : h1;
        const double h3 = j >= 3 ? h[j - 3][i] : h1;
        ASSERT_EQ(est.start_film_m()[i], m::predicted_film_m(h1, h2, h3, history))
            << "step " << k << " node " << i << " history " << history;
        ++checked;
      }
    }
    h.emplace_back(est.h_min_m().begin(), est.h_min_m().end());
    ++history;
  }
  EXPECT_EQ(checked, (400 - 2) * n);  // every step but the first and the one after reset_film
}

// Section evaluations per step over the benchmark's cycle (1500 rpm, 10 kHz, the bore-state
// supply: starved upstrokes with the flooded→starved band and the detachment limit). The
// local solve locates those regime boundaries on their own smooth functions, so even the
// hardest steps stay at a few evaluations per node; a bisection over the band needed ~22
// (the count before the boundary steps). A deterministic count, not a timing.
TEST(RingEstimatorSpeedPath, ACycleNeedsFewSectionEvaluationsAndCoupledIterations) {
  const Rig& r = rig();
  const m::RingEstimatorModel model(r.tables.view(), r.data.view());
  ASSERT_TRUE(model.ok()) << model.error();
  m::RingEstimator est(model);
  const int n = model.nodes();
  const std::vector<double> film_t(static_cast<std::size_t>(n), 343.15);
  const std::vector<double> bore_t(
      static_cast<std::size_t>(n) * static_cast<std::size_t>(r.data.geometry.bore_axial_nodes),
      340.0);
  m::RingEstimatorInputs in = bench_inputs();
  in.film_temperature_K = film_t;
  in.bore_temperature_K = bore_t;
  const double dtheta = 6.0 * in.speed_rpm * in.time_step_s;
  const int steps = static_cast<int>(720.0 / dtheta + 0.5);
  std::vector<double> per_node;
  int starved_steps = 0;
  long coupled_iterations = 0;
  // Seven cycles: two to reach the periodic bore film, one more for the carried reaction's
  // residual to settle (its coupled iterations per step go 0.19, 0.26, then 0.25–0.33), then
  // the evaluations over the third cycle and the coupled iterations over the last four.
  for (int k = 0; k < 7 * steps; ++k) {
    at_crank(in, (k % steps) * dtheta);
    ASSERT_NE(est.step(in), m::EstimatorStatus::kInvalidInput);
    if (k >= 3 * steps) coupled_iterations += est.coupling_iterations();
    if (k < 2 * steps || k >= 3 * steps) continue;
    per_node.push_back(static_cast<double>(est.local_evaluations()) / n);
    if (est.x1_over_b()[0] > 1e-3) ++starved_steps;
  }
  ASSERT_GT(starved_steps, steps / 20);  // the cycle does starve
  std::sort(per_node.begin(), per_node.end());
  const double median = per_node[per_node.size() / 2];
  const double p99 = per_node[static_cast<std::size_t>(0.99 * (per_node.size() - 1))];
  std::printf("section evaluations per node and step: median %.2f, p99 %.2f, max %.2f\n", median,
              p99, per_node.back());
  EXPECT_LE(median, 1.5);
  EXPECT_LE(p99, 9.0);
  EXPECT_LE(per_node.back(), 12.0);
  // The local balances carry the load each node carried at the end of the last step; the ring's
  // stiff bending modes then leave a coupled residual that grows only with the films' drift and
  // the local residuals: 0.30 coupled iterations per step (cycles 4–7). With S(h − d) of the
  // local films instead (their stiff-mode error fed back, ×~250 a step) every other step
  // needed one: 0.47.
  const double its = static_cast<double>(coupled_iterations) / (4.0 * steps);
  std::printf("coupled iterations per step (cycles 4-7): mean %.3f\n", its);
  EXPECT_LE(its, 0.42);
}

TEST(RingEstimatorSpeedPath, ViscosityFollowsAChangedFilmTemperature) {
  const Rig& r = rig();
  const m::RingEstimatorModel model(r.tables.view(), r.data.view());
  ASSERT_TRUE(model.ok()) << model.error();
  const int n = model.nodes();
  const std::vector<double> cold(static_cast<std::size_t>(n), 343.15);
  std::vector<double> warm = cold;
  warm[7] = 363.15;
  m::RingEstimator a(model), b(model);
  m::RingEstimatorInputs in = bench_inputs();
  const double dtheta = 6.0 * in.speed_rpm * in.time_step_s;
  auto step = [&](m::RingEstimator& e, const std::vector<double>& temp, int j) {
    at_crank(in, 90.0 + j * dtheta);  // mid-stroke: a film well above σ
    in.film_temperature_K = temp;
    return e.step(in);
  };
  for (int j = 0; j < 20; ++j) {
    ASSERT_NE(step(a, cold, j), m::EstimatorStatus::kInvalidInput);
    ASSERT_NE(step(b, cold, j), m::EstimatorStatus::kInvalidInput);
  }
  // a and b saw the same inputs: the same outputs, bit for bit.
  for (int i = 0; i < n; ++i) EXPECT_EQ(a.h_min_m()[i], b.h_min_m()[i]);
  // One node warmer in the next step: its viscosity (and so its friction) changes at once.
  ASSERT_NE(step(a, warm, 20), m::EstimatorStatus::kInvalidInput);
  ASSERT_NE(step(b, cold, 20), m::EstimatorStatus::kInvalidInput);
  EXPECT_NE(a.friction_N_per_m()[7], b.friction_N_per_m()[7]);
  EXPECT_NE(a.h_min_m()[7], b.h_min_m()[7]);
}

}  // namespace
