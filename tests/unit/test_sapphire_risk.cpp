// The online sapphire thermal-risk kernel (models/sapphire_risk.hpp) on hand-built views
// whose every number is worked out here: the step and the correction against hand
// arithmetic, the transform tables (slope 2: V − T_ref = 2 (T − T_ref)), the risk index
// picking the criterion and place it must, the heating rate exact on a ramp and blind to a
// correction, the principal stress and strength table against hand values, the statuses
// for non-finite, mis-sized and out-of-range input, view validation, and every RT entry
// point inside the no-allocation guard.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "no_alloc.hpp"
#include "ringguard/models/sapphire_risk.hpp"
#include "rng.hpp"
#include "tolerance.hpp"

namespace {

using namespace ringguard::models;
using ringguard::test::abs;
using ringguard::test::rel;

constexpr double kRef_K = 300.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Owns the arrays of a view. Transform: V − T_ref = slope·(T − T_ref) on [200, 1200] K.
struct ViewData {
  int order = 0, zones = 0, nodes = 0, cameras = 0, points = 0;
  double step_s = 1e-3, slope = 1.0;
  std::vector<double> transition, input, uniform, node_output, camera_output, gain;
  std::vector<double> stress_output, stress_offset, corr_value, transform_v, inverse_t;
  std::vector<int> node_fe, surface, wall_in, wall_out, corr_begin, corr_node, stress_t;
  std::vector<double> strength_t{kSapphireStrengthTemps_K.begin(), kSapphireStrengthTemps_K.end()};
  std::vector<double> strength_pa{kSapphireStrength_Pa.begin(), kSapphireStrength_Pa.end()};
  SapphireRiskLimits limits{};

  ViewData(int r, int z, int n, int c, int p, double table_slope = 1.0)
      : order(r), zones(z), nodes(n), cameras(c), points(p), slope(table_slope) {
    const auto s = [](int a) { return static_cast<std::size_t>(a); };
    transition.assign(s(r * r), 0.0);
    input.assign(s(r * (z + 4)), 0.0);
    uniform.assign(s(r), 0.0);
    node_output.assign(s(n * r), 0.0);
    camera_output.assign(s(c * r), 0.0);
    gain.assign(s(r * c), 0.0);
    stress_output.assign(s(3 * p * r), 0.0);
    stress_offset.assign(s(3 * p), 0.0);
    corr_begin.assign(s(3 * p + 1), 0);
    stress_t.assign(s(p), 0);
    for (int i = 0; i < n; ++i) node_fe.push_back(100 + i);
    for (int i = 0; i <= 1000; ++i) transform_v.push_back(kRef_K + slope * (200.0 + i - kRef_K));
    const double v0 = transform_v.front();
    for (int i = 0; i <= 2000; ++i)
      inverse_t.push_back(kRef_K + (v0 + i * slope * 0.5 - kRef_K) / slope);
  }
  // Column-major (i, j) accessors: rows are order, order, nodes, cameras, order, 3·points.
  double& a(int i, int j) { return transition[static_cast<std::size_t>(j * order + i)]; }
  double& b(int i, int j) { return input[static_cast<std::size_t>(j * order + i)]; }
  double& out(int i, int j) { return node_output[static_cast<std::size_t>(j * nodes + i)]; }
  double& cam(int i, int j) { return camera_output[static_cast<std::size_t>(j * cameras + i)]; }
  double& k(int i, int j) { return gain[static_cast<std::size_t>(j * order + i)]; }
  double& st(int i, int j) { return stress_output[static_cast<std::size_t>(j * 3 * points + i)]; }

  [[nodiscard]] SapphireRomView view() const {
    SapphireRomView v;
    v.order = order;
    v.zone_count = zones;
    v.node_count = nodes;
    v.camera_count = cameras;
    v.stress_point_count = points;
    v.step_s = step_s;
    v.reference_temp_K = kRef_K;
    v.transition = transition;
    v.input = input;
    v.uniform_coords = uniform;
    v.node_output = node_output;
    v.node_fe_index = node_fe;
    v.surface_nodes = surface;
    v.wall_inner_nodes = wall_in;
    v.wall_outer_nodes = wall_out;
    v.camera_output = camera_output;
    v.kalman_gain = gain;
    v.stress_output = stress_output;
    v.stress_offset_Pa = stress_offset;
    v.stress_corr_row_begin = corr_begin;
    v.stress_corr_node = corr_node;
    v.stress_corr_Pa_per_K = corr_value;
    v.stress_temperature_node = stress_t;
    v.transform_t0_K = 200.0;
    v.transform_dt_K = 1.0;
    v.transform_V_K = transform_v;
    v.inverse_v0_K = transform_v.front();
    v.inverse_dv_K = 0.5 * slope;
    v.inverse_T_K = inverse_t;
    v.ambient_K = {kRef_K, kRef_K, kRef_K, kRef_K};
    v.limits = limits;
    v.limits.strength_temps_K = strength_t;
    v.limits.strength_Pa = strength_pa;
    return v;
  }
};

// Order 2, one zone, four node outputs, two camera zones, one stress point (or `points`).
ViewData small_view(double slope = 1.0, int points = 1) {
  ViewData d(2, 1, 4, 2, points, slope);
  d.a(0, 0) = 0.9;
  d.a(0, 1) = 0.05;
  d.a(1, 1) = 0.8;
  d.b(0, 0) = 1e-4;
  d.b(1, 0) = 2e-4;
  d.b(0, 1) = 0.01;  // bore film
  d.out(0, 0) = 1.0;
  d.out(1, 1) = 1.0;
  d.out(2, 0) = 1.0;
  d.out(2, 1) = 1.0;
  d.out(3, 0) = 0.5;
  d.uniform = {1.0, 1.0};
  d.surface = {0, 1, 2};
  d.wall_in = {2};
  d.wall_out = {3};
  d.cam(0, 0) = 1.0;
  d.cam(1, 1) = 1.0;
  d.k(0, 0) = 0.5;
  d.k(1, 1) = 0.25;
  d.st(0, 0) = 1e6;
  d.st(1, 1) = 1e6;
  for (int p = 1; p < points; ++p) {  // further points: other mixes of the two coordinates
    d.st(3 * p, 1) = 2e6 * p;
    d.st(3 * p + 1, 0) = -1e6;
    d.st(3 * p + 2, 0) = 5e5;
  }
  return d;
}

// Identity dynamics: z⁺ = z + u (order = zones = nodes = 4), so one step from z = 0 sets
// the node temperatures to T_ref + u. Nodes 0, 1 are the surface, (2, 3) the wall pair,
// the stress point has σ_a = 1 MPa·z₀, σ_b = 1 MPa·z₁, τ = 1 MPa·z₂ and node 0's temperature.
ViewData identity_view() {
  ViewData d(4, 4, 4, 1, 1);
  for (int i = 0; i < 4; ++i) {
    d.a(i, i) = 1.0;
    d.b(i, i) = 1.0;
    d.out(i, i) = 1.0;
  }
  d.surface = {0, 1};
  d.wall_in = {2};
  d.wall_out = {3};
  d.cam(0, 0) = 1.0;
  d.k(0, 0) = 1.0;
  d.st(0, 0) = 1e6;
  d.st(1, 1) = 1e6;
  d.st(2, 2) = 1e6;
  return d;
}

TEST(SapphireRisk, StepAndOutputsMatchHandArithmetic) {
  for (double slope : {1.0, 2.0}) {
    const ViewData d = small_view(slope);
    SapphireRiskModel m(d.view());
    ASSERT_EQ(m.status(), SapphireStatus::kOk);
    const std::vector<double> u{1000.0};
    ASSERT_EQ(m.step(u), SapphireStatus::kOk);
    // z₁ = B u = (0.1, 0.2); V − T_ref = rows·z; T − T_ref = (V − T_ref)/slope.
    EXPECT_CLOSE(m.state()[0], 0.1, abs(1e-15));
    EXPECT_CLOSE(m.state()[1], 0.2, abs(1e-15));
    const double expect1[4] = {0.1, 0.2, 0.3, 0.05};
    for (int i = 0; i < 4; ++i) {
      EXPECT_CLOSE(m.node_temperatures_K()[static_cast<std::size_t>(i)],
                   kRef_K + expect1[i] / slope, abs(1e-9));
    }
    // A bore film 10 K above T_ref adds slope·10 K · 0.01 to z₀ per step.
    const std::vector<double> amb{kRef_K + 10.0, kRef_K, kRef_K, kRef_K};
    ASSERT_EQ(m.set_ambient(amb), SapphireStatus::kOk);
    ASSERT_EQ(m.step(u), SapphireStatus::kOk);
    // z₂ = A z₁ + B u = (0.09 + 0.01 + 0.1 + 0.1·slope, 0.16 + 0.2).
    EXPECT_CLOSE(m.state()[0], 0.2 + 0.1 * slope, abs(1e-12));
    EXPECT_CLOSE(m.state()[1], 0.36, abs(1e-12));
    // Stress point: σ_a = 1 MPa·z₀, σ_b = 1 MPa·z₁, τ = 0: σ₁ = max(σ_a, σ_b).
    EXPECT_CLOSE(m.stresses_Pa()[0], 1e6 * (0.2 + 0.1 * slope), rel(1e-12));
    EXPECT_CLOSE(m.stresses_Pa()[1], 1e6 * 0.36, rel(1e-12));
    EXPECT_CLOSE(m.principal_stresses_Pa()[0], 1e6 * std::max(0.2 + 0.1 * slope, 0.36), rel(1e-12));
    // reset: z = (V(T) − T_ref)·uniform.
    ASSERT_EQ(m.reset(310.0), SapphireStatus::kOk);
    EXPECT_CLOSE(m.state()[0], 10.0 * slope, abs(1e-9));
    EXPECT_CLOSE(m.state()[1], 10.0 * slope, abs(1e-9));
  }
}

TEST(SapphireRisk, CorrectionAppliesTheGainToTransformedInnovations) {
  for (double slope : {1.0, 2.0}) {
    ViewData d = small_view(slope);
    SapphireRiskModel m(d.view());
    const std::vector<double> u{1000.0};
    ASSERT_EQ(m.step(u), SapphireStatus::kOk);  // z = (0.1, 0.2)
    // ŷ = T_ref + (0.1, 0.2)/slope; ν = slope·(y − ŷ).
    EXPECT_CLOSE(m.camera_temperatures_K()[0], kRef_K + 0.1 / slope, abs(1e-9));
    const std::vector<double> y{kRef_K + 0.1 / slope + 1.0, kRef_K + 0.2 / slope - 1.0};
    const std::vector<double> rates_before(m.heating_rates_K_per_s().begin(),
                                           m.heating_rates_K_per_s().end());
    ASSERT_EQ(m.correct(y, std::vector<std::uint8_t>{1, 1}), SapphireStatus::kOk);
    EXPECT_CLOSE(m.state()[0], 0.1 + 0.5 * slope, abs(1e-9));
    EXPECT_CLOSE(m.state()[1], 0.2 - 0.25 * slope, abs(1e-9));
    // The correction is not a heating rate.
    for (std::size_t i = 0; i < rates_before.size(); ++i) {
      EXPECT_CLOSE(m.heating_rates_K_per_s()[i], rates_before[i], abs(1e-9));
    }
    // Zone 1 invalid: only zone 0 corrects.
    SapphireRiskModel m2(d.view());
    ASSERT_EQ(m2.step(u), SapphireStatus::kOk);
    ASSERT_EQ(m2.correct(y, std::vector<std::uint8_t>{1, 0}), SapphireStatus::kOk);
    EXPECT_CLOSE(m2.state()[0], 0.1 + 0.5 * slope, abs(1e-9));
    EXPECT_CLOSE(m2.state()[1], 0.2, abs(1e-12));
    // A non-finite value in a valid zone is left out and reported; the other zone applies.
    SapphireRiskModel m3(d.view());
    ASSERT_EQ(m3.step(u), SapphireStatus::kOk);
    const std::vector<double> y_nan{kNaN, y[1]};
    EXPECT_EQ(m3.correct(y_nan, std::vector<std::uint8_t>{1, 1}), SapphireStatus::kNonFiniteInput);
    EXPECT_CLOSE(m3.state()[0], 0.1, abs(1e-12));
    EXPECT_CLOSE(m3.state()[1], 0.2 - 0.25 * slope, abs(1e-9));
    // Nothing usable: no update.
    EXPECT_EQ(m3.correct(y, std::vector<std::uint8_t>{0, 0}), SapphireStatus::kNoMeasurement);
    EXPECT_EQ(m3.correct(y_nan, std::vector<std::uint8_t>{1, 0}), SapphireStatus::kNonFiniteInput);
    EXPECT_CLOSE(m3.state()[0], 0.1, abs(1e-12));
  }
}

// A correction folded into a phased step (what the real-time loop does with an IR frame) is
// correct() followed by step(): bit-identical state, node, camera and stress outputs, heating
// rates and risk, for any number of phases — 100 is the default 10 ms model at the 10 kHz
// loop, more phases than this small view has products, so most do no work; all zones
// invalid: the plain step; wrong sizes refused. The stress rows carry nonlinearity
// corrections (the phased step forms them in their own segment, stress point by stress point:
// two points, so that with many phases the segment is split; with slope 2 the transform is not
// the identity and the corrections are not zero).
TEST(SapphireRisk, PhasedStepWithCorrectionIsCorrectThenStep) {
  for (double slope : {1.0, 2.0}) {
    ViewData d = small_view(slope, 2);
    d.corr_begin = {0, 2, 3, 4, 5, 6, 8};
    d.corr_node = {0, 2, 1, 3, 0, 1, 2, 3};
    d.corr_value = {2e5, -1e5, 3e5, 5e4, -2e5, 1e5, 4e4, -3e4};
    if (slope != 1.0) {  // the corrections are in the stresses compared
      const ViewData no_corr = small_view(slope, 2);
      SapphireRiskModel plain(no_corr.view()), with(d.view());
      const std::vector<double> flux{1000.0};
      ASSERT_EQ(plain.step(flux), SapphireStatus::kOk);
      ASSERT_EQ(with.step(flux), SapphireStatus::kOk);
      EXPECT_NE(plain.stresses_Pa()[0], with.stresses_Pa()[0]);
      EXPECT_NE(plain.stresses_Pa()[3], with.stresses_Pa()[3]);
    }
    const std::vector<double> u{1000.0}, u2{1500.0};
    const std::vector<double> y{kRef_K + 0.1 / slope + 1.0, kRef_K + 0.2 / slope - 1.0};
    for (int phases : {1, 3, 7, 100}) {
      for (const std::vector<std::uint8_t>& valid :
           {std::vector<std::uint8_t>{1, 1}, std::vector<std::uint8_t>{1, 0},
            std::vector<std::uint8_t>{0, 0}}) {
        SapphireRiskModel a(d.view()), b(d.view());
        ASSERT_EQ(a.step(u), SapphireStatus::kOk);
        ASSERT_EQ(b.step(u), SapphireStatus::kOk);
        const SapphireStatus ca = a.correct(y, valid);
        const SapphireStatus sa = a.step(u2);
        ASSERT_EQ(b.begin_phased_step(u2, phases, y, valid), SapphireStatus::kOk);
        EXPECT_EQ(b.last_correction_status(), ca);
        SapphireStatus sb = SapphireStatus::kOk;
        int calls = 0;
        while (!b.advance_phased_step(sb)) ++calls;
        EXPECT_EQ(calls + 1, phases);
        EXPECT_EQ(sb, sa);
        const auto same = [](std::span<const double> p, std::span<const double> q) {
          if (p.size() != q.size()) return false;
          for (std::size_t i = 0; i < p.size(); ++i) {
            if (std::bit_cast<std::uint64_t>(p[i]) != std::bit_cast<std::uint64_t>(q[i])) {
              return false;
            }
          }
          return true;
        };
        EXPECT_TRUE(same(a.state(), b.state())) << phases;
        EXPECT_TRUE(same(a.node_temperatures_K(), b.node_temperatures_K())) << phases;
        EXPECT_TRUE(same(a.heating_rates_K_per_s(), b.heating_rates_K_per_s())) << phases;
        EXPECT_TRUE(same(a.camera_temperatures_K(), b.camera_temperatures_K())) << phases;
        EXPECT_TRUE(same(a.stresses_Pa(), b.stresses_Pa())) << phases;
        EXPECT_TRUE(same(a.principal_stresses_Pa(), b.principal_stresses_Pa())) << phases;
        EXPECT_EQ(std::bit_cast<std::uint64_t>(a.risk().index),
                  std::bit_cast<std::uint64_t>(b.risk().index));
      }
    }
    SapphireRiskModel c(d.view());
    EXPECT_EQ(c.begin_phased_step(u, 2, std::vector<double>{kRef_K}, std::vector<std::uint8_t>{1}),
              SapphireStatus::kSizeMismatch);
    EXPECT_FALSE(c.phased_step_pending());
  }
}

// One step of the identity view from z = 0 with node excesses u (K over T_ref).
SapphireRisk risk_after(const ViewData& d, std::vector<double> u) {
  SapphireRiskModel m(d.view());
  EXPECT_EQ(m.step(u), SapphireStatus::kOk);
  return m.risk();
}

TEST(SapphireRisk, RiskIndexPicksTheCriterionAndPlace) {
  ViewData d = identity_view();
  d.limits.surface_temp_limit_K = 400.0;
  d.limits.temp_ratio_base_K = 300.0;  // ratio = (T − 300)/100
  d.limits.wall_dT_limit_K = 50.0;
  d.limits.heating_rate_limit_K_per_s = 1e6;  // out of the way unless set below
  d.limits.safety_factor = 2.0;

  // Node 1 is 60 K over: (360 − 300)/100 = 0.6; the wall pair 2–3 at 20 K → 0.4.
  SapphireRisk r = risk_after(d, {0.0, 60.0, 20.0, 0.0});
  EXPECT_EQ(r.criterion, RiskCriterion::kSurfaceTemperature);
  EXPECT_EQ(r.location, 1);
  EXPECT_EQ(r.fe_node, 101);
  EXPECT_CLOSE(r.index, 0.6, abs(1e-9));
  EXPECT_CLOSE(r.terms[2].ratio, 0.4, abs(1e-9));
  EXPECT_CLOSE(r.terms[2].value, 20.0, abs(1e-9));

  // Outer hotter than inner by 40 K: |ΔT|/50 = 0.8 > 0.2 of the surface.
  r = risk_after(d, {5.0, 20.0, 0.0, 40.0});
  EXPECT_EQ(r.criterion, RiskCriterion::kWallTemperatureDifference);
  EXPECT_EQ(r.location, 0);
  EXPECT_EQ(r.fe_node, 102);
  EXPECT_CLOSE(r.index, 0.8, abs(1e-9));
  EXPECT_CLOSE(r.terms[2].value, -40.0, abs(1e-9));

  // Stress: σ_a = 100 MPa, σ_b = −50 MPa, τ = 40 MPa → σ₁ = 25 + √(75² + 40²) = 110 MPa at
  // node 0's temperature; make node 0 233.15 K over T_ref = 533.15 K: σ_t = 400 − 125·240/480
  // = 337.5 MPa, allowable 168.75 MPa, ratio 0.6519; surface (533.15 − 300)/100 = 2.33 wins,
  // so lift the temperature limit to see the stress.
  d.limits.surface_temp_limit_K = 1300.0;
  d.limits.wall_dT_limit_K = 1e6;
  // z = (233.15, −50, 40, 0) gives σ_a = 233.15 MPa: use the stress rows with a scale.
  d.st(0, 0) = 100e6 / 233.15;
  d.st(1, 1) = 1e6;
  d.st(2, 2) = 1e6;
  r = risk_after(d, {233.15, -50.0, 40.0, 0.0});
  EXPECT_CLOSE(r.terms[1].value, 110e6, rel(1e-9));
  EXPECT_CLOSE(r.terms[1].limit, 337.5e6 / 2.0, rel(1e-9));
  EXPECT_EQ(r.criterion, RiskCriterion::kThermalStress);
  EXPECT_EQ(r.location, 0);
  EXPECT_EQ(r.fe_node, 100);
  EXPECT_CLOSE(r.index, 110e6 / 168.75e6, rel(1e-9));

  // Heating rate: one step of ΔT from rest reads β ΔT/Δt (β = 1 − e^(−Δt/τ)), with
  // sign; a 1 K jump at Δt = 1 ms, τ = 0.2 s is 4.9875 K/s.
  ViewData h = identity_view();
  h.limits.heating_rate_limit_K_per_s = 2.0;
  r = risk_after(h, {0.0, -1.0, 0.0, 0.0});
  const double beta = -std::expm1(-1e-3 / 0.2);
  EXPECT_EQ(r.criterion, RiskCriterion::kHeatingRate);
  EXPECT_EQ(r.location, 1);
  EXPECT_CLOSE(r.terms[3].value, -beta / 1e-3, rel(1e-9));  // cooling counts, sign kept
  EXPECT_CLOSE(r.index, beta / 1e-3 / 2.0, rel(1e-9));
}

TEST(SapphireRisk, HeatingRateIsExactOnARamp) {
  ViewData d = identity_view();
  SapphireRiskModel m(d.view());
  const double ramp_K_per_s = 7.5;
  const std::vector<double> u{ramp_K_per_s * 1e-3, 0.0, 0.0, 0.0};
  for (int k = 0; k < 6000; ++k) ASSERT_EQ(m.step(u), SapphireStatus::kOk);  // 30 τ
  EXPECT_CLOSE(m.heating_rates_K_per_s()[0], ramp_K_per_s, rel(1e-9));
  EXPECT_CLOSE(m.heating_rates_K_per_s()[1], 0.0, abs(1e-12));

  // A camera correction moves node 0 by +10 K (gain 1 on z₀); with no heat after it the
  // temperature stays, so the next step's rate is 0 — not the β·10 K/Δt ≈ 50 K/s a jump
  // read as heating would give.
  SapphireRiskModel c(d.view());
  const std::vector<double> zero(4, 0.0);
  ASSERT_EQ(c.step(zero), SapphireStatus::kOk);
  const std::vector<double> y{c.camera_temperatures_K()[0] + 10.0};
  ASSERT_EQ(c.correct(y, std::vector<std::uint8_t>{1}), SapphireStatus::kOk);
  EXPECT_CLOSE(c.node_temperatures_K()[0], kRef_K + 10.0, abs(1e-9));
  ASSERT_EQ(c.step(zero), SapphireStatus::kOk);
  EXPECT_CLOSE(c.heating_rates_K_per_s()[0], 0.0, abs(1e-9));
}

TEST(SapphireRisk, NonFiniteAndMisSizedInputLeaveTheStateAlone) {
  const ViewData d = small_view();
  SapphireRiskModel m(d.view());
  ASSERT_EQ(m.step(std::vector<double>{1000.0}), SapphireStatus::kOk);
  const std::vector<double> z(m.state().begin(), m.state().end());
  const SapphireRisk before = m.risk();
  for (double bad : {kNaN, std::numeric_limits<double>::infinity()}) {
    EXPECT_EQ(m.step(std::vector<double>{bad}), SapphireStatus::kNonFiniteInput);
  }
  EXPECT_EQ(m.step(std::vector<double>{1.0, 2.0}), SapphireStatus::kSizeMismatch);
  EXPECT_EQ(m.correct(std::vector<double>{300.0}, std::vector<std::uint8_t>{1}),
            SapphireStatus::kSizeMismatch);
  EXPECT_EQ(m.set_ambient(std::vector<double>{300.0}), SapphireStatus::kSizeMismatch);
  EXPECT_EQ(m.set_ambient(std::vector<double>{300.0, kNaN, 300.0, 300.0}),
            SapphireStatus::kNonFiniteInput);
  EXPECT_EQ(m.reset(kNaN), SapphireStatus::kNonFiniteInput);
  ASSERT_EQ(m.state().size(), z.size());
  for (std::size_t i = 0; i < z.size(); ++i) EXPECT_EQ(m.state()[i], z[i]);
  EXPECT_EQ(m.risk().index, before.index);
  EXPECT_EQ(m.risk().criterion, before.criterion);

  // Finite but absurd input: the state would overflow to inf; it is held.
  const ViewData idv = identity_view();  // the view's memory outlives the model
  SapphireRiskModel big(idv.view());
  const std::vector<double> huge{1.5e308, 0.0, 0.0, 0.0};
  EXPECT_EQ(big.step(huge), SapphireStatus::kOutOfTableRange);  // 1.5e308 K: finite
  const double z0 = big.state()[0];
  EXPECT_EQ(big.step(huge), SapphireStatus::kNonFiniteState);
  EXPECT_EQ(big.state()[0], z0);
}

TEST(SapphireRisk, LeavingTheTablesIsFlaggedAndExtrapolatedLinearly) {
  ViewData d = identity_view();
  SapphireRiskModel m(d.view());
  // Node 0 to 1300 K: beyond the 1200 K table end, extrapolated on the end segment.
  EXPECT_EQ(m.step(std::vector<double>{1000.0, 0.0, 0.0, 0.0}), SapphireStatus::kOutOfTableRange);
  EXPECT_CLOSE(m.node_temperatures_K()[0], 1300.0, abs(1e-9));
  // Back in range, but the stress point's temperature (node 0) is above the strength
  // table (773.15 K): the end value is held and flagged.
  SapphireRiskModel m2(d.view());
  EXPECT_EQ(m2.step(std::vector<double>{600.0, 0.0, 0.0, 0.0}), SapphireStatus::kOutOfTableRange);
  EXPECT_CLOSE(m2.risk().terms[1].limit, 275e6 / 3.0, rel(1e-12));
}

TEST(SapphireRisk, InvalidViewsAreRefusedAndFailTowardAlarm) {
  const auto check = [](ViewData d, auto edit, const char* what) {
    SapphireRomView v = d.view();
    edit(d, v);
    EXPECT_EQ(validate(v), SapphireStatus::kInvalidView) << what;
    SapphireRiskModel m(v);
    EXPECT_EQ(m.status(), SapphireStatus::kInvalidView) << what;
    EXPECT_EQ(m.step(std::vector<double>{0.0}), SapphireStatus::kInvalidView) << what;
    EXPECT_TRUE(std::isinf(m.risk().index)) << what;
    EXPECT_EQ(m.risk().criterion, RiskCriterion::kNone) << what;
  };
  EXPECT_EQ(validate(small_view().view()), SapphireStatus::kOk);
  check(
      small_view(), [](ViewData&, SapphireRomView& v) { v.transition = v.transition.first(3); },
      "transition size");
  check(
      small_view(),
      [](ViewData& d, SapphireRomView& v) {
        d.surface[1] = 4;
        v.surface_nodes = d.surface;
      },
      "surface index out of range");
  check(
      small_view(),
      [](ViewData& d, SapphireRomView& v) {
        d.input[2] = kNaN;
        v.input = d.input;
      },
      "NaN in the input matrix");
  check(
      small_view(),
      [](ViewData& d, SapphireRomView& v) {
        d.inverse_t[7] = d.inverse_t[6];
        v.inverse_T_K = d.inverse_t;
      },
      "inverse table not increasing");
  check(
      small_view(), [](ViewData&, SapphireRomView& v) { v.limits.safety_factor = 0.5; },
      "safety factor < 1");
  check(
      small_view(), [](ViewData&, SapphireRomView& v) { v.step_s = 0.0; }, "step_s");
  check(
      small_view(), [](ViewData&, SapphireRomView& v) { v.ambient_K[2] = -1.0; }, "ambient");
  check(
      small_view(),
      [](ViewData& d, SapphireRomView& v) {
        d.corr_begin.back() = 1;
        v.stress_corr_row_begin = d.corr_begin;
      },
      "stress CSR end");
  check(
      small_view(),
      [](ViewData&, SapphireRomView& v) {
        v.limits.temp_ratio_base_K = v.limits.surface_temp_limit_K;
      },
      "temperature base ≥ limit");
}

TEST(SapphireRisk, RealTimeEntryPointsDoNotAllocate) {
  // A model of production size: order 140, 32 zones, 300 node outputs, 16 camera zones,
  // 20 stress points with a correction row each, random (stable) numbers.
  ViewData d(140, 32, 300, 16, 20);
  std::mt19937_64 rng = ringguard::test::test_rng();
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int i = 0; i < d.order; ++i) {
    for (int j = 0; j < d.order; ++j) d.a(i, j) = (i == j ? 0.9 : 0.0) + 1e-3 * uni(rng);
    for (int j = 0; j < d.zones + 4; ++j) d.b(i, j) = 1e-5 * uni(rng);
    for (int j = 0; j < d.cameras; ++j) d.k(i, j) = 0.01 * uni(rng);
  }
  for (double& x : d.node_output) x = 0.01 * uni(rng);  // keeps T within the tables
  for (double& x : d.camera_output) x = 0.1 * uni(rng);
  for (double& x : d.stress_output) x = 1e5 * uni(rng);
  for (int i = 0; i < d.nodes; i += 3) d.surface.push_back(i);
  for (int i = 1; i < d.nodes; i += 10) {
    d.wall_in.push_back(i);
    d.wall_out.push_back(i + 1);
  }
  for (int row = 0; row < 3 * d.points; ++row) {
    d.corr_node.push_back(3 * row % d.nodes);
    d.corr_value.push_back(1e6);
    d.corr_begin[static_cast<std::size_t>(row) + 1] = row + 1;
  }
  for (int p = 0; p < d.points; ++p) d.stress_t[static_cast<std::size_t>(p)] = 3 * p;
  SapphireRiskModel m(d.view());
  ASSERT_EQ(m.status(), SapphireStatus::kOk);
  const std::vector<double> flux(32, 2e4), amb{330.0, 300.0, 320.0, 320.0};
  const std::vector<double> y(16, 305.0);
  std::vector<std::uint8_t> valid(16, 1);
  valid[3] = 0;
  double sink = 0.0;
  std::array<SapphireStatus, 54> st{};
  std::size_t allocations = 0;
  {
    ringguard::test::NoAllocationScope guard("sapphire risk RT calls");
    std::size_t n = 0;
    for (int k = 0; k < 50; ++k) {
      st[n++] = m.step(flux);
      sink += m.risk().index;
    }
    st[n++] = m.correct(y, valid);
    st[n++] = m.set_ambient(amb);
    st[n++] = m.reset(310.0);
    st[n++] = m.step(std::span<const double>{});  // mis-sized: rejected without allocating
    sink += m.risk().terms[0].ratio + m.node_temperatures_K()[0] + m.stresses_Pa()[0];
    allocations = guard.allocations();
  }
  EXPECT_EQ(allocations, 0U);
  for (std::size_t i = 0; i + 1 < st.size(); ++i) EXPECT_EQ(st[i], SapphireStatus::kOk) << i;
  EXPECT_EQ(st.back(), SapphireStatus::kSizeMismatch);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(SapphireRisk, NamesOfStatusesAndCriteria) {
  EXPECT_STREQ(to_string(SapphireStatus::kOk), "ok");
  EXPECT_STREQ(to_string(SapphireStatus::kNonFiniteState), "non_finite_state");
  EXPECT_STREQ(to_string(RiskCriterion::kThermalStress), "thermal_stress");
  EXPECT_STREQ(to_string(RiskCriterion::kNone), "none");
}

}  // namespace
