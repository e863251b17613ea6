// The full cycle solve (offline/cycle.hpp) against what it must show (issue 4): symmetry of
// a round bore and of an order-n distortion, the bore film's mass balance, agreement with a
// single-section time march in a round bore (the coupling must vanish there), and
// convergence in crank step and node counts (reported).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "ringguard/models/kinematics.hpp"
#include "ringguard/models/lubricant.hpp"
#include "ringguard/models/ring_section.hpp"
#include "ringguard/offline/cycle.hpp"
#include "ringguard/offline/cycle_output.hpp"
#include "tolerance.hpp"

namespace {

using ringguard::models::EngineConfig;
using ringguard::offline::CycleResult;
using ringguard::offline::run_cycles;

// The optical engine (struct defaults) on a coarse grid so that a cycle takes well under a
// second: 31 ring nodes, 31 face nodes, 4° crank step.
EngineConfig coarse(int nodes_around = 31, double crank_step_deg = 4.0, int nodes_across = 31) {
  EngineConfig c;
  c.bore.temperature_axial_K = {{0.0, 0.1}, {343.15, 333.15}};
  c.ring.tangential_tension_N = 10.0;
  c.numerics.nodes_around = nodes_around;
  c.numerics.nodes_across = nodes_across;
  c.numerics.crank_step_deg = crank_step_deg;
  c.numerics.bore_axial_nodes = 60;
  c.numerics.max_cycles = 2;
  return c;
}

double at(const std::vector<double>& v, const CycleResult& r, int step, int node) {
  return v[static_cast<std::size_t>(step) * r.nodes + node];
}

TEST(Cycle, RoundBoreGivesIdenticalNodes) {
  const EngineConfig c = coarse();
  const CycleResult r = run_cycles(c);
  ASSERT_EQ(r.steps, 180);
  double worst = 0.0;
  for (int s = 0; s < r.steps; ++s) {
    const double ref = at(r.h_min_m, r, s, 0);
    ASSERT_TRUE(std::isfinite(ref)) << s;
    for (int i = 1; i < r.nodes; ++i) {
      worst = std::max(worst, std::abs(at(r.h_min_m, r, s, i) - ref) / ref);
      EXPECT_EQ(r.regime[static_cast<std::size_t>(s) * r.nodes + i],
                r.regime[static_cast<std::size_t>(s) * r.nodes]);
    }
  }
  std::printf("round bore: largest node-to-node film difference %.2e (relative)\n", worst);
  EXPECT_LT(worst, 1e-7);
  // Near the dead centres the starved sections reach their detachment limit, where the film
  // Newton stalls; the load-space fallback must converge those steps too.
  EXPECT_EQ(r.nonconverged_steps, 0);
  int at_limit = 0;
  for (const std::uint8_t st : r.status) {
    at_limit += st == static_cast<std::uint8_t>(ringguard::models::SectionStatus::kDetachmentLimit);
  }
  std::printf("round bore: %d node-steps at the detachment limit\n", at_limit);
  EXPECT_GT(at_limit, 0);  // the case does exercise the limit
}

TEST(Cycle, OrderThreeDistortionGivesThreeFoldResponse) {
  EngineConfig c = coarse(33);
  c.ring.topology = ringguard::models::RingTopology::kClosed;  // a split ring's gap breaks the
                                                               // rotational symmetry
  ringguard::models::DistortionOrder o3;
  o3.order = 3;
  o3.amplitude_m = 3e-6;
  o3.phase_rad = 0.2;
  c.bore.distortion.push_back(o3);
  const CycleResult r = run_cycles(c);
  double worst = 0.0, spread = 0.0;
  for (int s = 0; s < r.steps; ++s) {
    double lo = 1.0, hi = 0.0;
    for (int i = 0; i < r.nodes; ++i) {
      const double h = at(r.h_min_m, r, s, i);
      lo = std::min(lo, h);
      hi = std::max(hi, h);
      worst = std::max(worst, std::abs(at(r.h_min_m, r, s, (i + 11) % 33) - h) / h);
    }
    spread = std::max(spread, (hi - lo) / lo);
  }
  std::printf("order 3: node spread up to %.2f (relative), 3-fold mismatch %.2e\n", spread, worst);
  EXPECT_GT(spread, 0.05);  // the distortion does shape the film …
  EXPECT_LT(worst, 1e-6);   // … with the bore's three-fold symmetry
}

TEST(Cycle, BoreFilmMassBalanceCloses) {
  EngineConfig c = coarse();
  ringguard::models::HotSpot spot;  // evaporation varies around the bore
  spot.angle_rad = 0.5;
  spot.axial_m = 0.03;
  spot.amplitude_K = 60.0;
  spot.width_angle_rad = 0.4;
  spot.width_axial_m = 0.01;
  c.bore.hot_spots.push_back(spot);
  c.numerics.max_cycles = 3;
  const CycleResult r = run_cycles(c);
  ASSERT_GE(r.mass.size(), 2u);
  for (const auto& m : r.mass) {
    EXPECT_GT(m.deposited_m3, 0.0);
    EXPECT_GT(m.evaporated_m3, 0.0);
    EXPECT_LE(m.residual_rel, 1e-9);
    // Independent: the stored change from the ledger terms.
    EXPECT_NEAR(m.stored_change_m3, m.deposited_m3 - m.evaporated_m3 - m.picked_up_m3,
                1e-9 * m.deposited_m3);
  }
}

// In a round bore the ring's bending carries nothing, so every node must follow the
// single-section march: the prescribed-load solve with implicit squeeze from the previous
// step's film (fully flooded, so no film history is involved).
TEST(Cycle, RoundBoreFloodedEqualsSingleSectionMarch) {
  EngineConfig c = coarse(15);
  c.operating.supply = ringguard::models::SupplyMode::kFlooded;
  c.numerics.max_cycles = 1;
  const CycleResult r = run_cycles(c);
  // The march: same inputs as the cycle builds them (ring at z, bore temperature there).
  namespace m = ringguard::models;
  const m::CrankGeometry g{0.5 * c.geometry.stroke_m, c.geometry.conrod_m, c.geometry.pin_offset_m};
  const double omega = m::rpm_to_rad_per_s(c.operating.speed_rpm);
  const double dt = c.numerics.crank_step_deg / (6.0 * c.operating.speed_rpm);
  m::SectionInputs in;
  in.profile = m::FaceProfile::barrel(c.ring.axial_width_m, c.ring.crown_height_m);
  in.contact = {c.bore.sigma_m, c.bore.sigma_beta_eta, c.bore.sigma_over_beta,
                m::composite_modulus_Pa(c.ring.youngs_modulus_Pa, c.ring.poisson_ratio,
                                        c.bore.youngs_modulus_Pa, c.bore.poisson_ratio)};
  in.boundary_friction_coefficient = c.bore.boundary_friction;
  in.nodes = c.numerics.nodes_across;
  in.tolerance = 1e-10;
  in.time_step_s = dt;
  m::RingSectionSolver solver;
  m::SectionResult out;
  double h_prev = 0.0;
  int compared = 0;
  for (int s = 0; s < r.steps; ++s) {
    const auto pm = m::piston_motion(g, s * c.numerics.crank_step_deg, omega);
    in.ring_velocity_m_per_s = pm.velocity_m_per_s;
    const double z = c.geometry.top_ring_tdc_z_m + pm.position_m + 0.5 * c.ring.axial_width_m;
    in.viscosity_Pa_s =
        m::viscosity(c.oil.lubricant, c.bore.temperature_axial_K.at(z)).dynamic_Pa_s;
    in.pressure_top_Pa = r.p_cylinder_Pa[s] - c.operating.ambient_pressure_Pa;
    in.pressure_top_Pa = std::max(in.pressure_top_Pa, 0.0);
    in.pressure_bottom_Pa = r.p_below_Pa[s];
    in.applied_load_N_per_m = (r.p_back_Pa[s] + r.elastic_pressure_Pa) * c.ring.axial_width_m;
    if (s == 0) {
      in.squeeze = m::SqueezeMode::kExplicit;
      in.squeeze_rate_m_per_s = 0.0;
    } else {
      in.squeeze = m::SqueezeMode::kImplicit;
      in.previous_h_min_m = h_prev;
    }
    ASSERT_EQ(solver.solve_load(in, out), m::SectionStatus::kConverged) << s;
    h_prev = out.h_min_m;
    if (r.step_converged[s] != 0) {
      EXPECT_CLOSE(at(r.h_min_m, r, s, 7), out.h_min_m, ringguard::test::rel(1e-5)) << s;
      ++compared;
    }
  }
  EXPECT_GE(compared, r.steps * 9 / 10);
}

// Convergence in crank step and node counts, reported (the closing note of issue 4 gives the
// table), fully flooded. Halving the crank step must shrink the change of the cycle's minimum film
// and friction power (first-order implicit squeeze); the face-node count must already have settled
// at 41 nodes (the section's spatial discretisation is second order).
TEST(Cycle, ConvergesInCrankStepAndNodeCounts) {
  auto figures = [](EngineConfig c) {
    // Fully flooded: no section reaches the detachment limit (see the closing note), so
    // every step converges and the study measures discretisation alone.
    c.operating.supply = ringguard::models::SupplyMode::kFlooded;
    const CycleResult r = run_cycles(c);
    EXPECT_EQ(r.nonconverged_steps, 0)
        << c.numerics.crank_step_deg << " deg, " << c.numerics.nodes_across << " face nodes";
    const auto s = ringguard::offline::summarize(r, c);
    return std::pair{s.min_film_m, s.mean_friction_power_W};
  };
  std::vector<std::pair<double, double>> by_step, by_nodes;
  for (double step : {4.0, 2.0, 1.0}) by_step.push_back(figures(coarse(15, step)));
  for (int across : {21, 41, 81}) by_nodes.push_back(figures(coarse(15, 2.0, across)));
  for (int k = 0; k < 3; ++k) {
    std::printf("crank step %.0f deg: min film %.4f um, friction power %.3f W\n", 4.0 / (1 << k),
                by_step[k].first * 1e6, by_step[k].second);
  }
  constexpr int kAcross[3] = {21, 41, 81};
  for (int k = 0; k < 3; ++k) {
    std::printf("face nodes %d: min film %.4f um, friction power %.3f W\n", kAcross[k],
                by_nodes[k].first * 1e6, by_nodes[k].second);
  }
  auto rel = [](double a, double b) { return std::abs(a - b) / std::abs(b); };
  EXPECT_LT(std::abs(by_step[2].first - by_step[1].first),
            std::abs(by_step[1].first - by_step[0].first));
  EXPECT_LT(std::abs(by_step[2].second - by_step[1].second),
            std::abs(by_step[1].second - by_step[0].second));
  EXPECT_LT(rel(by_step[1].first, by_step[2].first), 0.05);
  EXPECT_LT(rel(by_step[1].second, by_step[2].second), 0.01);
  EXPECT_LT(rel(by_nodes[1].first, by_nodes[2].first), 5e-3);
  EXPECT_LT(rel(by_nodes[1].second, by_nodes[2].second), 5e-3);
}

TEST(Cycle, RejectsAnInvalidConfiguration) {
  EngineConfig c = coarse();
  c.geometry.bore_m = -1.0;
  EXPECT_THROW((void)run_cycles(c), std::invalid_argument);
}

}  // namespace
