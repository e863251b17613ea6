// The reduced ring estimator's fast paths (issue 6, speed): the load-only section evaluation
// (reduced_section with full = false, the local Newton iterations' evaluation) gives exactly
// the loads of the full one, and the per-node viscosity lookup follows a film temperature that
// changes between steps. Conditions as the benchmark's (bench_ring_estimator.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ringguard/models/cylinder_pressure.hpp"
#include "ringguard/models/ring_estimator.hpp"
#include "ringguard/models/ring_tables.hpp"
#include "ringguard/offline/cycle.hpp"
#include "ringguard/offline/ring_tables.hpp"

namespace {

namespace m = ringguard::models;
namespace o = ringguard::offline;

struct Rig {
  m::EngineConfig cfg;
  m::RingTables tables;
  m::RingEstimatorData data;
  Rig() {
    cfg.bore.temperature_axial_K = {{0.0, 0.1}, {343.15, 333.15}};
    cfg.ring.tangential_tension_N = 10.0;
    cfg.numerics.nodes_across = 31;
    tables = o::generate_ring_tables(cfg);
    data = o::make_ring_estimator_data(cfg);
  }
};

const Rig& rig() {
  static const Rig r;
  return r;
}

TEST(RingEstimatorSpeedPath, LoadOnlySectionEqualsTheFullOnesLoads) {
  const m::RingTablesView t = rig().tables.view();
  const double sigma = t.sigma_m;
  int detached = 0, attached = 0;
  for (const double v : {-6.0, -1.5, -0.3, -0.05, 0.05, 1.5, 6.0}) {
    for (const double p : {0.0, 2e4, 3e5}) {
      for (const double supply : {0.05e-6, 0.3e-6, 1.0e-6}) {
        for (const double h_prev_over_sigma : {1.5, 3.0, 8.0}) {
          m::NodeConditions c;
          c.ring_velocity_m_per_s = v;
          c.viscosity_Pa_s = 0.008;
          c.pressure_top_Pa = p;
          c.supplied_film_m = supply;
          c.previous_h_min_m = h_prev_over_sigma * sigma;
          c.time_step_s = 1e-4;
          for (int k = 0; k <= 200; ++k) {
            const double h = sigma * (1.0 + 1e-3 * std::pow(4e4, k / 200.0));
            const m::ReducedSection full = m::reduced_section(t, c, h, true);
            const m::ReducedSection load = m::reduced_section(t, c, h, false);
            ASSERT_EQ(full.load_hydro_N_per_m, load.load_hydro_N_per_m) << v << " " << h;
            ASSERT_EQ(full.load_asperity_N_per_m, load.load_asperity_N_per_m);
            ASSERT_EQ(full.d_load_d_h, load.d_load_d_h) << v << " " << h;
            ASSERT_EQ(full.detached, load.detached);
            ASSERT_EQ(full.out_of_range, load.out_of_range);
            (full.detached ? detached : attached) += 1;
          }
        }
      }
    }
  }
  EXPECT_GT(detached, 0);  // the sweep reaches the detachment limit …
  EXPECT_GT(attached, 0);  // … and the attached films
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
