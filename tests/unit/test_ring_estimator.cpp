// The reduced ring estimator against the full 3-D cycle solve (issue 6 targets) at held-out
// operating points: speeds, intake pressures and bore temperatures that no table axis holds
// (the tables are dimensionless — ring_tables.hpp — so every point is "off the grid"), one
// with a hot spot and the bore-state supply, one with a constant supply. Both run on a
// coarse-but-real configuration: the optical engine with 31 face nodes, 2° crank steps.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <vector>

#include "ring_test_config.hpp"
#include "ringguard/offline/estimator_validation.hpp"
#include "ringguard/offline/ring_tables.hpp"

namespace {

namespace m = ringguard::models;
namespace o = ringguard::offline;

using ringguard::test::table_grid_from_env;

m::EngineConfig coarse(int nodes_around = 31) {
  return ringguard::test::coarse_ring_config(nodes_around);
}

void print(const o::ValidationReport& r) {
  auto line = [](const char* what, const o::ErrorStats& s) {
    std::printf("  %-34s n = %6zu  median %7.3f %%  p95 %7.3f %%  max %8.3f %%\n", what, s.count,
                100 * s.median, 100 * s.p95, 100 * s.max);
  };
  for (const auto& p : r.points) {
    std::printf(
        "%s: %d cycles, full solve %.1f s, estimator %.3f s (%.1f µs/step, %.1f "
        "evaluations, %.2f coupled iterations per step); not converged: estimator %d, "
        "full %d\n",
        p.label.c_str(), p.cycles, p.full_solve_s, p.estimator_s, p.estimator_step_us,
        p.evaluations_per_step, p.coupling_iterations_per_step, p.estimator_not_converged,
        p.full_not_converged);
    line("h_min (away from dead centres)", p.h_min);
    line("h_min (dead centres ±10°)", p.h_min_dead_centres);
    line("h_min (full solve not converged)", p.h_min_reference_unconverged);
    line("ring friction per step (away)", p.friction_step);
    std::printf(
        "  cycle-mean friction %.3f %%, friction power %.3f %%, asperity load %.3f %%, "
        "bore wear/cycle %.3f %%, ring wear/cycle %.3f %%, regime agreement %.2f %%\n",
        100 * p.friction_mean_rel, 100 * p.friction_power_mean_rel, 100 * p.asperity_mean_rel,
        100 * p.wear_cycle_rel, 100 * p.ring_wear_cycle_rel, 100 * p.regime_agreement);
  }
  line("ALL h_min (away from dead centres)", r.h_min_all);
  line("ALL h_min (dead centres)", r.h_min_dead_centres_all);
}

TEST(RingEstimatorAccuracy, HeldOutPointsMeetTheTargets) {
  const m::EngineConfig base = coarse(31);
  o::RingTableReport rep;
  const m::RingTables tables = o::generate_ring_tables(base, table_grid_from_env(), {}, 0, &rep);
  std::printf("tables: %zu solves in %.2f s, %.2f MiB\n", rep.solves, rep.wall_s,
              tables.bytes() / 1048576.0);
  std::vector<o::HeldOutPoint> points(2);
  points[0].label = "1230 rpm, 97 kPa, +7 K, hot spot, bore-state supply";
  points[0].speed_rpm = 1230.0;
  points[0].intake_pressure_Pa = 97e3;
  points[0].bore_temperature_shift_K = 7.0;
  m::HotSpot spot;
  spot.angle_rad = 1.1;
  spot.axial_m = 0.02;
  spot.amplitude_K = 35.0;
  spot.width_angle_rad = 0.5;
  spot.width_axial_m = 0.015;
  points[0].hot_spots.push_back(spot);
  points[1].label = "1730 rpm, 131 kPa, -4 K, constant supply 1.3 um";
  points[1].speed_rpm = 1730.0;
  points[1].intake_pressure_Pa = 131e3;
  points[1].bore_temperature_shift_K = -4.0;
  points[1].supply_constant_m = 1.3e-6;
  o::ValidationSettings vs;
  const o::ValidationReport r = o::validate_estimator(base, points, vs, &tables);
  print(r);
  if (const char* dump = std::getenv("RINGGUARD_ESTIMATOR_TRACE")) {  // per-step traces as CSV
    if (std::FILE* f = std::fopen(dump, "w")) {
      std::fprintf(
          f, "point,crank_deg,h_full_m,h_est_m,friction_full,friction_est,asp_full,asp_est\n");
      for (std::size_t k = 0; k < r.points.size(); ++k) {
        const auto& p = r.points[k];
        for (std::size_t s = 0; s < p.crank_deg.size(); ++s) {
          std::fprintf(f, "%zu,%g,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e\n", k, p.crank_deg[s],
                       p.h_node0_full_m[s], p.h_node0_est_m[s], p.friction_full_N[s],
                       p.friction_est_N[s], p.asperity_full_N[s], p.asperity_est_N[s]);
        }
      }
      std::fclose(f);
    }
  }
  for (const auto& p : r.points) {
    EXPECT_LE(p.h_min.median, 0.02) << p.label;
    EXPECT_LE(p.h_min.p95, 0.05) << p.label;
    EXPECT_LE(p.friction_mean_rel, 0.03) << p.label;
    EXPECT_LE(p.wear_cycle_rel, 0.05) << p.label;
  }
}

}  // namespace
