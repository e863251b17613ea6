// Shared by the ring-table and ring-estimator tests and benchmarks: the coarse engine they run
// on, the table grid (the defaults, or a study's override), and a driven engine cycle.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <vector>

#include "ringguard/models/cylinder_pressure.hpp"
#include "ringguard/models/engine_config.hpp"
#include "ringguard/models/ring_estimator.hpp"
#include "ringguard/offline/cycle.hpp"
#include "ringguard/offline/ring_tables.hpp"

namespace ringguard::test {

/// The default engine (91 ring nodes, 120 bore cells) with a bore temperature profile and a
/// tensioned ring, its tables on 31 face nodes (generation speed only: the estimator's step
/// cost and the reduced model are the same): the estimator speed benchmark's engine.
inline models::EngineConfig estimator_bench_config() {
  models::EngineConfig c;
  c.bore.temperature_axial_K = {{0.0, 0.1}, {343.15, 333.15}};
  c.ring.tangential_tension_N = 10.0;
  c.numerics.nodes_across = 31;
  return c;
}

/// estimator_bench_config() on a coarse grid: nodes_around ring nodes, 2° steps, 60 bore
/// cells, ≤ 4 cycles.
inline models::EngineConfig coarse_ring_config(int nodes_around = 31) {
  models::EngineConfig c = estimator_bench_config();
  c.numerics.nodes_around = nodes_around;
  c.numerics.crank_step_deg = 2.0;
  c.numerics.bore_axial_nodes = 60;
  c.numerics.max_cycles = 4;
  return c;
}

/// Grid studies: RINGGUARD_TABLE_GRID="film_nodes,supply_nodes,gas_intervals,squeeze_intervals"
/// overrides the default grid (the defaults are what the assertions are about).
inline offline::RingTableGrid table_grid_from_env() {
  offline::RingTableGrid g;
  if (const char* e = std::getenv("RINGGUARD_TABLE_GRID")) {
    (void)std::sscanf(e, "%d,%d,%d,%d", &g.film_nodes, &g.supply_nodes, &g.gas_intervals,
                      &g.squeeze_intervals);
  }
  return g;
}

/// A driven engine for the estimator: 1500 rpm, 10 kHz steps through consecutive crank angles,
/// the configuration's cylinder pressure at the top edge and behind the ring.
struct CycleDrive {
  models::RingEstimatorInputs in;
  std::vector<double> p_cyl;
  double dtheta = 0.0;
  long k = 0;
  explicit CycleDrive(const models::EngineConfig& cfg) {
    in.time_step_s = 1e-4;
    in.speed_rpm = 1500.0;
    dtheta = 6.0 * in.speed_rpm * in.time_step_s;
    const int n = static_cast<int>(720.0 / dtheta + 0.5);
    for (int j = 0; j < n; ++j)
      p_cyl.push_back(models::modelled_cylinder_pressure_Pa(cfg, j * dtheta));
  }
  const models::RingEstimatorInputs& next() {
    const auto j = static_cast<std::size_t>(k % static_cast<long>(p_cyl.size()));
    in.crank_deg = static_cast<double>(j) * dtheta;
    in.cylinder_pressure_Pa = in.back_pressure_Pa = p_cyl[j];
    ++k;
    return in;
  }
};

}  // namespace ringguard::test
