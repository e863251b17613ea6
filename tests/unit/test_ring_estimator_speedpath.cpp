// The reduced ring estimator's fast paths (issue 6, speed): the load-only section evaluation
// (reduced_section with full = false, the local Newton iterations' evaluation) gives exactly
// the loads of the full one; the supply-regime boundary functions the local solve steps onto
// (w = 1/ψ and ψ_det) carry derivatives that agree with finite differences; a cycle needs few
// section evaluations per node, on its starved upstrokes too; and the per-node viscosity
// lookup follows a film temperature that changes between steps. Conditions as the
// benchmark's (bench_ring_estimator.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <vector>

#include "ring_test_config.hpp"
#include "ringguard/models/cylinder_pressure.hpp"
#include "ringguard/models/ring_estimator.hpp"
#include "ringguard/models/ring_tables.hpp"
#include "ringguard/offline/cycle.hpp"
#include "ringguard/offline/ring_tables.hpp"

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

TEST(RingEstimatorSpeedPath, LoadOnlySectionEqualsTheFullOnesLoads) {
  const m::RingTablesView t = rig().tables.view();
  int detached = 0, attached = 0;
  sweep({-6.0, -1.5, -0.3, -0.05, 0.05, 1.5, 6.0}, {0.05e-6, 0.3e-6, 1.0e-6},
        [&](const m::NodeConditions& c, double h) {
          const m::ReducedSection full = m::reduced_section(t, c, h, true);
          const m::ReducedSection load = m::reduced_section(t, c, h, false);
          ASSERT_EQ(full.load_hydro_N_per_m, load.load_hydro_N_per_m)
              << c.ring_velocity_m_per_s << " " << h;
          ASSERT_EQ(full.load_asperity_N_per_m, load.load_asperity_N_per_m);
          ASSERT_EQ(full.d_load_d_h, load.d_load_d_h) << c.ring_velocity_m_per_s << " " << h;
          ASSERT_EQ(full.detached, load.detached);
          ASSERT_EQ(full.out_of_range, load.out_of_range);
          (full.detached ? detached : attached) += 1;
        });
  EXPECT_GT(detached, 0);  // the sweep reaches the detachment limit …
  EXPECT_GT(attached, 0);  // … and the attached films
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
          const m::ReducedSection a = m::reduced_section(t, c, h, false);
          const m::ReducedSection b = m::reduced_section(t, c, h + dh, false);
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
  m::RingEstimatorInputs in;
  in.time_step_s = 1e-4;
  in.speed_rpm = 1500.0;
  in.film_temperature_K = film_t;
  in.bore_temperature_K = bore_t;
  const double dtheta = 6.0 * in.speed_rpm * in.time_step_s;
  const int steps = static_cast<int>(720.0 / dtheta + 0.5);
  std::vector<double> per_node;
  int starved_steps = 0;
  long coupled_iterations = 0;
  // Seven cycles: two to reach the periodic bore film, one more for the carried reaction's
  // residual to settle (its coupled iterations per cycle go 0.00, 0.18, then 0.35–0.38), then
  // the evaluations over the third cycle and the coupled iterations over the last four.
  for (int k = 0; k < 7 * steps; ++k) {
    in.crank_deg = (k % steps) * dtheta;
    in.cylinder_pressure_Pa = in.back_pressure_Pa =
        m::modelled_cylinder_pressure_Pa(r.cfg, in.crank_deg);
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
  // the local residuals: 0.36 coupled iterations per step (cycles 4–7). With S(h − d) of the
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
  m::RingEstimatorInputs in;
  in.time_step_s = 1e-4;
  in.speed_rpm = 1500.0;
  const double dtheta = 6.0 * in.speed_rpm * in.time_step_s;
  auto step = [&](m::RingEstimator& e, const std::vector<double>& temp, int j) {
    in.crank_deg = 90.0 + j * dtheta;  // mid-stroke: a film well above σ
    in.cylinder_pressure_Pa = in.back_pressure_Pa =
        m::modelled_cylinder_pressure_Pa(r.cfg, in.crank_deg);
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
