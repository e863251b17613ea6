// The sapphire model of a configuration (offline/sapphire_model.hpp) and the reduced-model
// features it relies on: the pattern input (a flux map of known shape), the film law
// linearised about the wall temperature, the thermo-elastic stress map, set_state online.
// Oracles: the FE's own steady state (exact for a linear material), the nonlinear FE, and
// CylinderThermalStress directly.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <vector>

#include "ringguard/models/sapphire_risk.hpp"
#include "ringguard/offline/sapphire_model.hpp"
#include "ringguard/offline/thermal_fe.hpp"
#include "ringguard/offline/thermal_rom.hpp"
#include "ringguard/offline/thermal_stress.hpp"
#include "tolerance.hpp"

namespace {

using namespace ringguard::offline;
namespace models = ringguard::models;

constexpr double kBoreRadius_m = 0.0455;
constexpr double kOuterRadius_m = 0.0575;
constexpr double kLength_m = 0.12;

ThermalMaterial constant_material(double k_W_per_mK) {
  return ThermalMaterial{[k_W_per_mK](double) { return k_W_per_mK; },
                         [](double) { return 3980.0 * 780.0; }};
}

// A gas side whose temperature falls along the bore (hot at the top, as a motored cylinder's
// cycle-mean gas temperature seen by low positions only around BDC), as h(z) and a flux map.
struct GasSide {
  ThermalBcs bcs;
  std::vector<double> pattern;
};

GasSide gas_side(const CylinderThermalFe& fe) {
  GasSide s;
  const auto& g = fe.geometry();
  s.bcs.inner.convection = {0.0, 480.0};
  for (int j = 0; j <= g.n_z; ++j) {
    const double zeta = fe.node_z_m(j) / g.length_m;
    for (int i = 0; i < g.n_theta; ++i) {
      const double h = zeta < 0.8 ? 150.0 * (1.0 - zeta) : 0.0;
      const double t_gas = 480.0 - 150.0 * zeta;  // K
      s.bcs.inner.h_node_W_per_m2K.push_back(h);
      s.pattern.push_back(h * (t_gas - 480.0));  // h(z)(T̄(z) − T̄)
    }
  }
  s.bcs.inner.flux_node_W_per_m2 = s.pattern;
  s.bcs.outer = {20.0, 298.15};
  s.bcs.end_z0 = {300.0, 333.15};
  s.bcs.end_zL = {300.0, 353.15};
  return s;
}

TEST(SapphireModel, PatternInputReproducesItsFluxMapExactly) {
  const CylinderGeometry g{kBoreRadius_m, kOuterRadius_m, kLength_m, 8, 6, 2};  // 168 nodes
  CylinderThermalFe probe(g, constant_material(30.0), ThermalBcs{});
  GasSide gs = gas_side(probe);
  CylinderThermalFe fe(g, constant_material(30.0), gs.bcs);
  BoreZoneLayout zones{2, 2, 0.0, 0.0, 0.0, gs.pattern};
  ASSERT_EQ(zone_input_count(zones), 5);
  ThermalRomOptions opt;
  opt.reference_temp_K = 340.0;
  opt.transform_exponent = 0.0;  // constant k: V = T, the model is the FE's linear system
  const ThermalRomOutputs outs =
      bore_monitoring_outputs(fe, 0.0, 0.0, 1, 1, {2, 1, 0, 0, 0, 0, false});
  const ThermalRom rom = build_thermal_rom_with_order(fe, zones, outs, opt, 0);  // full order
  ASSERT_EQ(rom.zone_count, 5);
  const Eigen::VectorXd t_fe = fe.solve_steady(Eigen::VectorXd::Constant(fe.node_count(), 340.0));
  Eigen::VectorXd u = Eigen::VectorXd::Zero(5);
  u[4] = pattern_scale_W_per_m2(zones);
  const Eigen::VectorXd field = rom_field_K(rom, rom_steady_state(rom, u));
  const double err = (field - t_fe).cwiseAbs().maxCoeff();
  const double span = t_fe.maxCoeff() - t_fe.minCoeff();
  std::printf("pattern input: steady |ROM − FE| = %.2e K over a %.2f K spread\n", err, span);
  EXPECT_LT(err, 1e-8);
  // Without the pattern (only its zone means would be possible): the map matters here.
  u[4] = 0.0;
  EXPECT_GT((rom_field_K(rom, rom_steady_state(rom, u)) - t_fe).cwiseAbs().maxCoeff(), 1.0);

  // Bad patterns are refused by name.
  BoreZoneLayout bad = zones;
  bad.pattern_W_per_m2.pop_back();
  EXPECT_THROW((void)bore_zone_map(fe, bad), std::invalid_argument);
  bad = zones;
  for (double& q : bad.pattern_W_per_m2) q = 0.0;
  EXPECT_THROW((void)bore_zone_map(fe, bad), std::invalid_argument);
}

TEST(SapphireModel, FilmLawLinearisedAtTheWallFollowsAFarAmbient) {
  // Sapphire's k(T) falls 46 → 25 W/(m·K) from 0 to 100 °C; a 480 K gas on a ≈ 335 K bore.
  const CylinderGeometry g{kBoreRadius_m, kOuterRadius_m, kLength_m, 8, 6, 2};
  CylinderThermalFe probe(g, sapphire_material(), ThermalBcs{});
  GasSide gs = gas_side(probe);
  CylinderThermalFe fe(g, sapphire_material(), gs.bcs);
  const Eigen::VectorXd t_fe = fe.solve_steady(Eigen::VectorXd::Constant(fe.node_count(), 340.0));
  double inner = 0.0;
  for (int i = 0; i < g.n_theta * (g.n_z + 1); ++i) inner += t_fe[i];
  inner /= g.n_theta * (g.n_z + 1);
  const BoreZoneLayout zones{2, 2, 0.0, 0.0, 0.0, gs.pattern};
  const ThermalRomOutputs outs =
      bore_monitoring_outputs(fe, 0.0, 0.0, 1, 1, {2, 1, 0, 0, 0, 0, false});
  Eigen::VectorXd u = Eigen::VectorXd::Zero(5);
  u[4] = pattern_scale_W_per_m2(zones);
  const auto steady_error = [&](double t_ref, bool at_wall) {
    ThermalRomOptions opt;
    opt.reference_temp_K = t_ref;
    if (at_wall)
      opt.film_wall_temp_K = {inner, t_fe[fe.node_index(0, 3, g.n_r)], t_fe[fe.node_index(0, 0, 1)],
                              t_fe[fe.node_index(0, g.n_z, 1)]};
    const ThermalRom rom = build_thermal_rom_with_order(fe, zones, outs, opt, 0);
    return (rom_field_K(rom, rom_steady_state(rom, u)) - t_fe).cwiseAbs().maxCoeff();
  };
  const double at_ambient = steady_error(inner, false), at_wall = steady_error(inner, true);
  const double far_ref = steady_error(inner + 20.0, true);
  std::printf(
      "film law in V: steady error %.3f K linearised at T∞, %.3f K at the wall (T_ref = wall "
      "mean %.2f K); %.3f K with T_ref 20 K above\n",
      at_ambient, at_wall, inner, far_ref);
  EXPECT_LT(at_wall, 0.3 * at_ambient);
  // What remains is the transform's error over the field's own spread about T_ref.
  const double spread = t_fe.maxCoeff() - t_fe.minCoeff();
  std::printf("  field spread %.2f K: remaining error %.2f %% of it\n", spread,
              100 * at_wall / spread);
  EXPECT_LT(at_wall, 0.02 * spread);  // the p = ½ transform's class (test_thermal_rom: ≈ 1 %)
  EXPECT_GT(far_ref, at_wall) << "the transform is exact at T_ref: distance costs accuracy";
}

TEST(SapphireModel, StressOutputsAreTheStressFeAtThePoints) {
  const CylinderGeometry g{kBoreRadius_m, kOuterRadius_m, kLength_m, 12, 6, 2};
  CylinderThermalFe fe(g, sapphire_material(), ThermalBcs{{{50.0, 300.0}, {}, {}}, {}, {}, {}});
  const CylinderThermalStress stress(g);
  const std::vector<StressPoint> pts{{0, 0, false}, {5, 3, true}, {11, 6, false}};
  const StressOutputMap map = cylinder_stress_outputs(fe, stress, pts);
  ASSERT_EQ(map.point_count, 3);
  EXPECT_EQ(map.temperature_node[1], fe.node_index(5, 3, g.n_r));
  EXPECT_EQ(map.names[1], "outer_th150_z060mm");
  Eigen::VectorXd t(fe.node_count());
  for (int n = 0; n < fe.node_count(); ++n) t[n] = 300.0 + 40.0 * std::sin(0.37 * n);
  const Eigen::VectorXd s = map.stress_Pa(t);
  const ThermalStressField f = stress.solve(t);
  const int q1 = 3 * g.n_theta + 5, q2 = 6 * g.n_theta + 11;
  EXPECT_EQ(s[0], f.inner.hoop_Pa[0]);
  EXPECT_EQ(s[4], f.outer.axial_Pa[static_cast<std::size_t>(q1)]);
  EXPECT_EQ(s[8], f.inner.shear_theta_z_Pa[static_cast<std::size_t>(q2)]);
  // Affine in T, zero at a uniform stress-free temperature.
  EXPECT_LT(map.stress_Pa(Eigen::VectorXd::Constant(fe.node_count(), 293.15)).cwiseAbs().maxCoeff(),
            1e-3);
  EXPECT_THROW((void)cylinder_stress_outputs(fe, stress, {{12, 0, false}}), std::invalid_argument);
  EXPECT_THROW(
      (void)cylinder_stress_outputs(
          fe, CylinderThermalStress({kBoreRadius_m, kOuterRadius_m, kLength_m, 12, 6, 3}), pts),
      std::invalid_argument);
}

TEST(SapphireModel, OnlineSetStateMatchesTheOfflineOutputs) {
  const CylinderGeometry g{kBoreRadius_m, kOuterRadius_m, kLength_m, 8, 6, 2};
  ThermalBcs bcs;
  bcs.inner.convection = {300.0, 400.0};
  bcs.outer = {20.0, 298.15};
  CylinderThermalFe fe(g, sapphire_material(), bcs);
  const BoreZoneLayout zones{2, 2, 0.0, 0.0, 0.0, {}};
  ThermalRomOptions opt;
  opt.film_wall_temp_K = {360.0, 340.0, 350.0, 350.0};
  const ThermalRom rom = build_thermal_rom_with_order(
      fe, zones, bore_monitoring_outputs(fe, 0.0, 0.0, 1, 1, {2, 1, 0, 0, 0, 0, false}), opt, 0);
  const ThermalRomOnline online(rom);
  models::SapphireRiskModel m(online.view());
  ASSERT_EQ(m.status(), models::SapphireStatus::kOk);
  const Eigen::VectorXd u = (Eigen::VectorXd(4) << 1e4, 0.0, 2e3, 0.0).finished();
  const Eigen::VectorXd z = rom_steady_state(rom, u);
  ASSERT_EQ(m.set_state(std::span<const double>(z.data(), static_cast<std::size_t>(z.size()))),
            models::SapphireStatus::kOk);
  const Eigen::VectorXd t_off = rom_node_temperatures_K(rom, z);
  for (Eigen::Index i = 0; i < t_off.size(); ++i) {
    EXPECT_NEAR(m.node_temperatures_K()[static_cast<std::size_t>(i)], t_off[i], 1e-9);
  }
  // At the steady state the online step (same film linearisation) stays put.
  const std::vector<double> uz(u.data(), u.data() + u.size());
  for (int k = 0; k < 100; ++k) ASSERT_EQ(m.step(uz), models::SapphireStatus::kOk);
  for (Eigen::Index i = 0; i < t_off.size(); ++i) {
    EXPECT_NEAR(m.node_temperatures_K()[static_cast<std::size_t>(i)], t_off[i], 1e-6);
  }
  // Bad sizes and values leave the state alone.
  const std::vector<double> short_z(static_cast<std::size_t>(z.size() - 1), 0.0);
  EXPECT_EQ(m.set_state(short_z), models::SapphireStatus::kSizeMismatch);
  std::vector<double> nan_z(static_cast<std::size_t>(z.size()), 0.0);
  nan_z[0] = std::nan("");
  EXPECT_EQ(m.set_state(nan_z), models::SapphireStatus::kNonFiniteInput);
  EXPECT_NEAR(m.node_temperatures_K()[0], t_off[0], 1e-6);
}

}  // namespace
