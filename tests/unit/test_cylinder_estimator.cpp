// The composed estimator (models/cylinder_estimator.hpp): the ring inside it gives exactly a
// bare RingEstimator's outputs on the same inputs; the film temperature it reads from the
// sapphire model is the closed form of the field it holds; its thermal state equals a bare
// SapphireRiskModel stepped with the zone means of the friction heat computed here by an
// independent formulation (a fine quadrature of the band flux over each zone, and energy
// conservation); the phased thermal step is bit-identical to step(); the composed step
// allocates nothing over thousands of steps; a bad coupling is rejected.
// Ring: real tables on a small grid (coarse optical engine). Sapphire: a hand-built view.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "no_alloc.hpp"
#include "ring_test_config.hpp"
#include "ringguard/models/cylinder_estimator.hpp"
#include "ringguard/offline/cycle.hpp"
#include "ringguard/offline/ring_tables.hpp"

namespace {

namespace m = ringguard::models;
namespace o = ringguard::offline;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kRef_K = 340.0;

struct Ring {
  m::EngineConfig cfg = ringguard::test::coarse_ring_config(31);
  m::RingTables tables;
  m::RingEstimatorData data;
  Ring() {
    o::RingTableGrid g;  // small grid: the composition, not the table accuracy, is tested
    g.film_nodes = 24;
    g.supply_nodes = 9;
    g.gas_intervals = 6;
    g.squeeze_intervals = 4;
    tables = o::generate_ring_tables(cfg, g);
    data = o::make_ring_estimator_data(cfg);
  }
};
Ring& ring() {
  static Ring r;
  return r;
}

// A reduced thermal model by hand: order 3, 8 × 4 friction zones + 1 extra input, node
// outputs on a 6 × 5 bore grid. Transform V = T (slope 1). State z: V − T_ref at a node
// (θ, z) = z0 + z1·(z − z_mid)/0.01 m + z2·cos θ (so the field is known in closed form).
struct Thermal {
  static constexpr int kOrder = 3, kZones = 33, kNa = 6, kNb = 5;
  std::vector<double> transition, input, uniform{1.0, 0.0, 0.0}, node_output, transform_v,
      inverse_t, theta, zb, strength_t{293.15, 773.15}, strength_pa{400e6, 275e6}, fixed;
  std::vector<int> node_fe, surface, grid, corr_begin{0, 0, 0, 0}, stress_t{0};
  // One stress point (3 rows) and two camera zones, so every phase segment has work.
  std::vector<double> stress_output{1e5, 2e5, -1e5, 3e4, 0.0, 1e4, 0.0, 5e4, 2e4},
      stress_offset{1e6, -2e6, 3e5}, camera_output{1.0, 1.0, 0.2, -0.2, 0.0, 0.5},
      gain{0.1, 0.0, 0.0, 0.1, 0.0, 0.0};
  double z_mid = 0.05;
  m::SapphireRomView v;
  Thermal() {
    transition = {0.999, 0.0, 0.0, 0.0, 0.998, 0.0, 0.0, 0.0, 0.997};  // column-major
    input.assign(static_cast<std::size_t>(kOrder * (kZones + 4)), 0.0);
    for (int j = 0; j < kZones; ++j) {  // zone j heats z0, tilts z1 by its row, z2 by column
      const int col = j % 8, row = j / 8;
      input[static_cast<std::size_t>(j * kOrder + 0)] = 1e-6;
      input[static_cast<std::size_t>(j * kOrder + 1)] = 2e-7 * (row - 1.5);
      input[static_cast<std::size_t>(j * kOrder + 2)] = 3e-7 * std::cos(kTwoPi * (col + 0.5) / 8);
    }
    for (int b = 0; b < kNb; ++b) zb.push_back(0.01 + 0.02 * b);
    for (int a = 0; a < kNa; ++a) theta.push_back(kTwoPi * a / kNa + 0.1);
    node_output.assign(static_cast<std::size_t>(kNa * kNb * kOrder), 0.0);
    const int nodes = kNa * kNb;
    for (int b = 0; b < kNb; ++b) {
      for (int a = 0; a < kNa; ++a) {
        const int k = b * kNa + a;
        node_output[static_cast<std::size_t>(0 * nodes + k)] = 1.0;
        node_output[static_cast<std::size_t>(1 * nodes + k)] = (zb[b] - z_mid) / 0.01;
        node_output[static_cast<std::size_t>(2 * nodes + k)] = std::cos(theta[a]);
        node_fe.push_back(k);
        surface.push_back(k);
        grid.push_back(k);
      }
    }
    for (int i = 0; i <= 1000; ++i) transform_v.push_back(200.0 + i);
    for (int i = 0; i <= 1000; ++i) inverse_t.push_back(200.0 + i);
    fixed.assign(kZones, 0.0);
    fixed[kZones - 1] = 5e3;  // the extra (gas pattern) input, held
    v.order = kOrder;
    v.zone_count = kZones;
    v.node_count = nodes;
    v.step_s = 1e-3;
    v.reference_temp_K = kRef_K;
    v.transition = transition;
    v.input = input;
    v.uniform_coords = uniform;
    v.node_output = node_output;
    v.node_fe_index = node_fe;
    v.surface_nodes = surface;
    v.transform_t0_K = 200.0;
    v.transform_dt_K = 1.0;
    v.transform_V_K = transform_v;
    v.inverse_v0_K = 200.0;
    v.inverse_dv_K = 1.0;
    v.inverse_T_K = inverse_t;
    v.ambient_K = {kRef_K, kRef_K, kRef_K, kRef_K};
    v.camera_count = 2;
    v.camera_output = camera_output;
    v.kalman_gain = gain;
    v.stress_point_count = 1;
    v.stress_output = stress_output;
    v.stress_offset_Pa = stress_offset;
    v.stress_corr_row_begin = corr_begin;
    v.stress_temperature_node = stress_t;
    v.limits.strength_temps_K = strength_t;
    v.limits.strength_Pa = strength_pa;
  }
  [[nodiscard]] m::CylinderCouplingView coupling(double z_top, double z_bottom) const {
    m::CylinderCouplingView c;
    c.zone_columns = 8;
    c.zone_rows = 4;
    c.zone_theta0_rad = 0.2;
    c.zone_z_top_m = z_top;
    c.zone_z_bottom_m = z_bottom;
    c.friction_to_bore_fraction = 0.6;
    c.fixed_zone_flux_W_per_m2 = fixed;
    c.grid_theta_rad = theta;
    c.grid_z_m = zb;
    c.grid_node = grid;
    c.loop_step_s = 1e-4;
    return c;
  }
};

using Drive = ringguard::test::CycleDrive;

double zone_top(const m::RingEstimatorModel& model) { return model.geometry().top_ring_tdc_z_m; }
double zone_bottom(const m::RingEstimatorModel& model) {
  const auto& g = model.geometry();
  return g.top_ring_tdc_z_m + 2.0 * g.crank.crank_radius_m + g.ring_width_m;
}

TEST(CylinderEstimator, RingOutputsEqualABareEstimatorsOnTheSameInputs) {
  Ring& r = ring();
  Thermal th;
  const m::RingEstimatorModel model(r.tables.view(), r.data.view());
  ASSERT_TRUE(model.ok()) << model.error();
  m::CylinderEstimator cyl(model, th.v, th.coupling(zone_top(model), zone_bottom(model)));
  ASSERT_TRUE(cyl.ok()) << cyl.error();
  m::RingEstimator bare(model);
  Drive drive(r.cfg);
  const auto n = static_cast<std::size_t>(model.nodes());
  const auto cells = n * static_cast<std::size_t>(model.geometry().bore_axial_nodes);
  std::vector<double> bore(cells);
  for (int s = 0; s < 2400; ++s) {
    const m::RingEstimatorInputs& in = drive.next();
    // The bare estimator gets the temperatures the composed one used: the film temperature
    // it reports and the bore field from the model as it stands before the step.
    for (std::size_t i = 0; i < n; ++i) {
      for (int k = 0; k < model.geometry().bore_axial_nodes; ++k) {
        const auto& g = model.geometry();
        const double dz = (g.bore_z_bottom_m - g.bore_z_top_m) / g.bore_axial_nodes;
        bore[i * g.bore_axial_nodes + k] =
            cyl.bore_temperature_K(kTwoPi * i / n, g.bore_z_top_m + (k + 0.5) * dz);
      }
    }
    m::CylinderEstimatorInputs ci;
    ci.ring = in;
    const m::CylinderStatus st = cyl.step(ci);
    m::RingEstimatorInputs bi = in;
    bi.film_temperature_K = cyl.film_temperature_K();
    bi.bore_temperature_K = bore;
    const m::EstimatorStatus sb = bare.step(bi);
    ASSERT_EQ(st.ring, sb) << "step " << s;
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_EQ(cyl.ring().h_min_m()[i], bare.h_min_m()[i]) << "step " << s << " node " << i;
      ASSERT_EQ(cyl.ring().friction_power_W_per_m()[i], bare.friction_power_W_per_m()[i]);
      ASSERT_EQ(cyl.ring().bore_wear_rate_m2_per_s()[i], bare.bore_wear_rate_m2_per_s()[i]);
    }
    if (s % 97 == 0) {  // the bore film state too
      for (int k = 0; k < model.geometry().bore_axial_nodes; k += 7) {
        ASSERT_EQ(cyl.ring().bore_film_m(5, k), bare.bore_film_m(5, k));
      }
    }
  }
}

// The film temperature the ring gets is the model's field at (φ_i, z_ring + b/2): with the
// state set, T = T_ref + z0 + z1 (z − z_mid)/0.01 + z2·(cos interpolated linearly in θ
// between grid angles); z2 = 0 makes it exactly linear in z, which bilinear interpolation
// reproduces between grid rows and holds beyond the last.
TEST(CylinderEstimator, FilmTemperatureIsTheModelsFieldAtTheRing) {
  Ring& r = ring();
  Thermal th;
  const m::RingEstimatorModel model(r.tables.view(), r.data.view());
  m::CylinderEstimator cyl(model, th.v, th.coupling(zone_top(model), zone_bottom(model)));
  ASSERT_TRUE(cyl.ok()) << cyl.error();
  const std::vector<double> state{3.0, 1.5, 0.0};
  ASSERT_EQ(cyl.thermal().set_state(state), m::SapphireStatus::kOk);
  Drive drive(r.cfg);
  const double b = model.geometry().ring_width_m;
  for (int s = 0; s < 5; ++s) {  // less than one sub-interval: the state is not stepped
    m::CylinderEstimatorInputs ci;
    ci.ring = drive.next();
    (void)cyl.step(ci);
    const double z = std::clamp(cyl.ring().ring_z_m() + 0.5 * b, th.zb.front(), th.zb.back());
    const double want = kRef_K + 3.0 + 1.5 * (z - th.z_mid) / 0.01;
    for (double t : cyl.film_temperature_K()) EXPECT_NEAR(t, want, 1e-9);
  }
  // Measured film temperatures replace the model's.
  std::vector<double> measured(static_cast<std::size_t>(model.nodes()), 351.0);
  m::CylinderEstimatorInputs ci;
  ci.ring = drive.next();
  ci.measured_film_temperature_K = measured;
  (void)cyl.step(ci);
  for (double t : cyl.film_temperature_K()) EXPECT_EQ(t, 351.0);
}

// Independent formulation of the zone means: the band flux q(θ, z) = split·|P_i|/b on
// node i's arc and the band, integrated over each zone by a midpoint rule in θ (4000 points
// per zone column) and exactly in z, over the zone area; averaged over the sub-interval.
std::vector<double> zone_means_by_quadrature(const m::CylinderCouplingView& c, int n, double b,
                                             const std::vector<double>& power, double z_ring) {
  std::vector<double> q(static_cast<std::size_t>(c.zone_columns * c.zone_rows), 0.0);
  const int per_col = 4000;
  const double dcol = kTwoPi / c.zone_columns;
  const double dz = (c.zone_z_bottom_m - c.zone_z_top_m) / c.zone_rows;
  for (int col = 0; col < c.zone_columns; ++col) {
    double mean_p = 0.0;  // mean of |P| over the column's arc
    for (int s = 0; s < per_col; ++s) {
      const double th = c.zone_theta0_rad + (col + (s + 0.5) / per_col) * dcol;
      const double u = std::fmod(th / (kTwoPi / n) + 0.5, static_cast<double>(n));
      const int i = static_cast<int>(std::floor(u)) % n;
      mean_p += std::abs(power[static_cast<std::size_t>(i)]) / per_col;
    }
    for (int row = 0; row < c.zone_rows; ++row) {
      const double r0 = c.zone_z_top_m + row * dz;
      const double ov = std::max(0.0, std::min(z_ring + b, r0 + dz) - std::max(z_ring, r0));
      q[static_cast<std::size_t>(row * c.zone_columns + col)] =
          c.friction_to_bore_fraction * mean_p / b * ov / dz;
    }
  }
  return q;
}

TEST(CylinderEstimator, ThermalStateEqualsTheModelSteppedWithTheMeanZoneFlux) {
  Ring& r = ring();
  Thermal th;
  const m::RingEstimatorModel model(r.tables.view(), r.data.view());
  const m::CylinderCouplingView cpl = th.coupling(zone_top(model), zone_bottom(model));
  m::CylinderEstimator cyl(model, th.v, cpl);
  ASSERT_TRUE(cyl.ok()) << cyl.error();
  ASSERT_EQ(cyl.substep_loop_steps(), 10);
  m::SapphireRiskModel bare(th.v);        // stepped with the quadrature means
  m::SapphireRiskModel bare_exact(th.v);  // stepped with the composed object's own means
  Drive drive(r.cfg);
  const int n = model.nodes();
  const double b = model.geometry().ring_width_m;
  std::vector<double> acc(static_cast<std::size_t>(Thermal::kZones), 0.0);
  std::vector<std::vector<double>> states, states_exact;
  int committed = 0;
  double max_rel = 0.0, energy_rel = 0.0, power_mean = 0.0;
  for (int s = 0; s < 1600; ++s) {
    m::CylinderEstimatorInputs ci;
    ci.ring = drive.next();
    const m::CylinderStatus st = cyl.step(ci);
    ASSERT_NE(st.ring, m::EstimatorStatus::kInvalidInput);
    const std::vector<double> p(cyl.ring().friction_power_W_per_m().begin(),
                                cyl.ring().friction_power_W_per_m().end());
    const std::vector<double> q = zone_means_by_quadrature(cpl, n, b, p, cyl.ring().ring_z_m());
    for (std::size_t z = 0; z < q.size(); ++z) acc[z] += q[z] / 10.0;
    // Energy: the composed object's zone means × zone areas = split × the interval's mean
    // friction power (the band never leaves the zone rows here).
    for (double x : p) {
      power_mean += cpl.friction_to_bore_fraction * std::abs(x) * 0.5 * model.geometry().bore_m *
                    kTwoPi / n / 10.0;
    }
    if (st.thermal_committed) {
      ++committed;
      ASSERT_FALSE(states.empty());
      const auto& want = states[static_cast<std::size_t>(committed - 1)];
      const auto& want_exact = states_exact[static_cast<std::size_t>(committed - 1)];
      for (std::size_t j = 0; j < want.size(); ++j) {
        const double got = cyl.thermal().state()[j];
        ASSERT_EQ(got, want_exact[j]) << "phased != step() at sub-step " << committed;
        max_rel = std::max(max_rel, std::abs(got - want[j]) / std::max(std::abs(want[j]), 1e-3));
      }
    }
    if ((s + 1) % 10 == 0) {  // the sub-interval closed: the bare models take the step now
      for (int z = 0; z < Thermal::kZones; ++z) acc[static_cast<std::size_t>(z)] += th.fixed[z];
      ASSERT_EQ(bare.step(acc), m::SapphireStatus::kOk);
      states.emplace_back(bare.state().begin(), bare.state().end());
      const std::vector<double> own(cyl.last_zone_flux_W_per_m2().begin(),
                                    cyl.last_zone_flux_W_per_m2().end());
      ASSERT_EQ(bare_exact.step(own), m::SapphireStatus::kOk);
      states_exact.emplace_back(bare_exact.state().begin(), bare_exact.state().end());
      std::fill(acc.begin(), acc.end(), 0.0);
      const double area = 0.5 * model.geometry().bore_m * kTwoPi / cpl.zone_columns *
                          (cpl.zone_z_bottom_m - cpl.zone_z_top_m) / cpl.zone_rows;
      double zone_power = 0.0;
      for (int z = 0; z < cpl.zone_columns * cpl.zone_rows; ++z) zone_power += own[z] * area;
      if (power_mean > 0.0) {
        energy_rel = std::max(energy_rel, std::abs(zone_power - power_mean) / power_mean);
      }
      power_mean = 0.0;
    }
  }
  EXPECT_EQ(committed, 159);  // one sub-interval of lag
  EXPECT_LE(energy_rel, 1e-12);
  EXPECT_LE(max_rel, 1e-4) << "zone means differ from the quadrature";
  EXPECT_GT(std::abs(cyl.thermal().state()[0]), 1e-3);  // the friction heat did arrive
  std::printf("thermal state vs quadrature: max relative difference %.2e (energy %.1e)\n", max_rel,
              energy_rel);
}

// IR frames offered every 7 loop steps, camera_period_steps 3: each correction goes into the
// first thermal step begun at least 3 thermal steps after the previous one, with the newest
// frame. A bare model doing correct(frame) then step(mean flux) at those steps has the
// composed object's state bit for bit at every commit.
TEST(CylinderEstimator, CameraFramesCorrectTheThermalStepAtTheDesignedPeriod) {
  Ring& r = ring();
  Thermal th;
  const m::RingEstimatorModel model(r.tables.view(), r.data.view());
  m::CylinderCouplingView cpl = th.coupling(zone_top(model), zone_bottom(model));
  cpl.camera_period_steps = 3;
  m::CylinderEstimator cyl(model, th.v, cpl);
  ASSERT_TRUE(cyl.ok()) << cyl.error();
  m::SapphireRiskModel bare(th.v);
  Drive drive(r.cfg);
  std::vector<double> frame(2, kRef_K);
  const std::vector<std::uint8_t> valid{1, 1};
  std::vector<double> held;
  int since = 0, corrections = 0, commits = 0;
  std::vector<std::vector<double>> want;
  for (int s = 0; s < 1200; ++s) {
    m::CylinderEstimatorInputs ci;
    ci.ring = drive.next();
    if (s % 7 == 0) {
      frame = {kRef_K + 2.0 + 0.01 * s, kRef_K + 1.0 - 0.005 * s};
      ci.camera_K = frame;
      ci.camera_valid = valid;
      held = frame;
    }
    const m::CylinderStatus st = cyl.step(ci);
    ASSERT_NE(st.ring, m::EstimatorStatus::kInvalidInput);
    if (st.thermal_committed) {
      ASSERT_LT(static_cast<std::size_t>(commits), want.size());
      for (std::size_t j = 0; j < want[commits].size(); ++j) {
        ASSERT_EQ(cyl.thermal().state()[j], want[commits][j]) << "commit " << commits;
      }
      ++commits;
    }
    if ((s + 1) % 10 == 0) {  // interval closed
      const std::vector<double> own(cyl.last_zone_flux_W_per_m2().begin(),
                                    cyl.last_zone_flux_W_per_m2().end());
      const bool correct_now = !held.empty() && since + 1 >= 3;
      EXPECT_EQ(st.correction_begun, correct_now) << s;
      if (correct_now) {
        EXPECT_EQ(bare.correct(held, valid), st.correction);
        held.clear();
        since = 0;
        ++corrections;
      } else {
        ++since;
      }
      ASSERT_NE(bare.step(own), m::SapphireStatus::kInvalidView);
      want.emplace_back(bare.state().begin(), bare.state().end());
    }
  }
  EXPECT_EQ(commits, 119);
  EXPECT_EQ(corrections, 40);  // every 3rd thermal step (a frame is always held by then)
  // Mismatched frame sizes are refused without advancing.
  m::CylinderEstimatorInputs bad;
  bad.ring = drive.next();
  const std::vector<double> one{kRef_K};
  bad.camera_K = one;
  bad.camera_valid = valid;
  EXPECT_EQ(cyl.step(bad).ring, m::EstimatorStatus::kInvalidInput);
}

TEST(CylinderEstimator, StepAllocatesNothing) {
  Ring& r = ring();
  Thermal th;
  const m::RingEstimatorModel model(r.tables.view(), r.data.view());
  m::CylinderEstimator cyl(model, th.v, th.coupling(zone_top(model), zone_bottom(model)));
  ASSERT_TRUE(cyl.ok()) << cyl.error();
  Drive drive(r.cfg);
  int commits = 0;
  {
    ringguard::test::NoAllocationScope guard("composed estimator step");
    for (int s = 0; s < 4000; ++s) {
      m::CylinderEstimatorInputs ci;
      ci.ring = drive.next();
      const m::CylinderStatus st = cyl.step(ci);
      commits += st.thermal_committed ? 1 : 0;
    }
  }
  EXPECT_EQ(commits, 399);
}

TEST(CylinderEstimator, RejectsABadCouplingAndBadInput) {
  Ring& r = ring();
  Thermal th;
  const m::RingEstimatorModel model(r.tables.view(), r.data.view());
  m::CylinderCouplingView c = th.coupling(zone_top(model), zone_bottom(model));
  c.loop_step_s = 3e-4;  // 1 ms is not a whole number of 0.3 ms
  m::CylinderEstimator bad(model, th.v, c);
  EXPECT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find("whole number"), std::string::npos) << bad.error();
  m::CylinderEstimatorInputs ci;
  ci.ring.time_step_s = 1e-4;
  EXPECT_EQ(bad.step(ci).ring, m::EstimatorStatus::kInvalidInput);
  c = th.coupling(zone_top(model), zone_bottom(model));
  c.zone_rows = 5;  // 40 friction zones > 33 model zones
  EXPECT_FALSE(m::CylinderEstimator(model, th.v, c).ok());
  c = th.coupling(zone_top(model), zone_bottom(model));
  std::vector<int> grid_bad(th.grid);
  grid_bad[3] = 1000;
  c.grid_node = grid_bad;
  EXPECT_FALSE(m::CylinderEstimator(model, th.v, c).ok());
  // Bad input: wrong Δt, wrong measured size; nothing advances.
  m::CylinderEstimator cyl(model, th.v, th.coupling(zone_top(model), zone_bottom(model)));
  ASSERT_TRUE(cyl.ok());
  Drive drive(r.cfg);
  ci.ring = drive.next();
  for (const double dt : {0.0, -1e-4, 0.2, std::numeric_limits<double>::quiet_NaN()}) {
    ci.ring.time_step_s = dt;
    EXPECT_EQ(cyl.step(ci).ring, m::EstimatorStatus::kInvalidInput) << dt;
  }
  ci.ring.time_step_s = 1e-4;
  std::vector<double> short_t(3, 340.0);
  ci.measured_film_temperature_K = short_t;
  EXPECT_EQ(cyl.step(ci).ring, m::EstimatorStatus::kInvalidInput);
  EXPECT_EQ(cyl.ring().time_s(), 0.0);
}

}  // namespace
