// Shared by the ring-table and ring-estimator tests: the coarse engine they run on, and the
// table grid (the defaults, or a study's override).
#pragma once

#include <cstdio>
#include <cstdlib>

#include "ringguard/models/engine_config.hpp"
#include "ringguard/offline/ring_tables.hpp"

namespace ringguard::test {

/// The default engine with a bore temperature profile and a tensioned ring, on a coarse
/// grid: nodes_around ring nodes, 31 face nodes, 2° steps, 60 bore cells, ≤ 4 cycles.
inline models::EngineConfig coarse_ring_config(int nodes_around = 31) {
  models::EngineConfig c;
  c.bore.temperature_axial_K = {{0.0, 0.1}, {343.15, 333.15}};
  c.ring.tangential_tension_N = 10.0;
  c.numerics.nodes_around = nodes_around;
  c.numerics.nodes_across = 31;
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

}  // namespace ringguard::test
