// The reduced sapphire conduction model (offline/thermal_rom.hpp) and the FE linearisation it
// rests on, against results it does not produce itself:
//  - linearise(): its matrices, stepped by backward Euler and solved for the steady state,
//    reproduce CylinderThermalFe::step / solve_steady for a constant k (a separate assembly
//    path through the Picard loop); the zone areas add up to the exact bore area 2π r_i L;
//  - the full-order model (every FE mode, exact zero-order hold) equals the dense matrix-
//    exponential solution of the FE system (Padé, unsupported/Eigen/MatrixFunctions) to
//    round-off, and the FE's own backward Euler converges to it at first order;
//  - the reduced model's steady state equals CylinderThermalFe::solve_steady;
//  - the transform V(T) against its closed form for piecewise-linear k (p = 1);
//  - reduced model vs the nonlinear FE (sapphire k(T), Picard, backward Euler with Richardson
//    extrapolation) on a ring moving over the stroke at 1500 rpm with a scuffing hot spot
//    growing over 3 s: bore temperatures ≤ 1 % of the peak rise, through-wall ΔT and a
//    stress map measured, the transform exponents p = 0, ½, 1 compared, error vs order;
//  - the Kalman gain against an independent Riccati iteration and its closed-loop radius;
//    the online model (models/sapphire_risk.hpp) corrected by a noisy camera converges from
//    a wrong initial state to the nonlinear FE, while the uncorrected model does not;
//  - the online model steps exactly as the offline rom_step;
//  - bad input rejected with std::invalid_argument naming the value.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "ringguard/models/kinematics.hpp"
#include "ringguard/models/sapphire_risk.hpp"
#include "ringguard/offline/sapphire_model.hpp"
#include "ringguard/offline/thermal_fe.hpp"
#include "ringguard/offline/thermal_rom.hpp"
#include "rng.hpp"
#include "tolerance.hpp"

namespace {

using namespace ringguard::offline;
namespace models = ringguard::models;
using ringguard::test::abs;
using ringguard::test::rel;

constexpr double kPi = std::numbers::pi;
constexpr double kBoreRadius_m = 0.0455;  // 91 mm bore (PHYSICS.md)
constexpr double kOuterRadius_m = 0.0555;
constexpr double kLength_m = 0.1;

ThermalMaterial constant_material(double k_W_per_mK) {
  return ThermalMaterial{[k_W_per_mK](double) { return k_W_per_mK; },
                         [](double) { return 3980.0 * 780.0; }};
}

// Gas film on the bore, still air outside, metal spacers at the ends (test assumptions).
ThermalBcs engine_bcs() {
  ThermalBcs bcs;
  bcs.inner.convection = {400.0, 333.15};
  bcs.outer = {15.0, 300.0};
  bcs.end_z0 = {100.0, 320.0};
  bcs.end_zL = {100.0, 320.0};
  return bcs;
}

CameraLayout full_camera() { return CameraLayout{4, 3, 0.0, 0.0, 0.0, 0.0, false}; }

// The nodal flux (W/m², bore-node indexing) of zone fluxes: every node takes its zone's.
std::vector<double> nodal_from_zones(const std::vector<int>& zone_of_node,
                                     const Eigen::VectorXd& u) {
  std::vector<double> q(zone_of_node.size(), 0.0);
  for (std::size_t i = 0; i < q.size(); ++i) q[i] = zone_of_node[i] < 0 ? 0.0 : u[zone_of_node[i]];
  return q;
}

// ---------------------------------------------------------------------------------------------
TEST(ThermalRomLinearise, MatchesFeStepAndSteadyStateForConstantConductivity) {
  const CylinderGeometry g{kBoreRadius_m, kOuterRadius_m, kLength_m, 12, 6, 3};
  ThermalBcs bcs = engine_bcs();
  CylinderThermalFe fe(g, constant_material(30.0), bcs);
  const BoreZoneLayout zones{4, 2, 0.3, 0.0, 0.0, {}};
  const std::vector<int> zmap = bore_zone_map(fe, zones);
  const ThermalLinearSystem sys = fe.linearise(333.15, zmap, 8);
  const int n = fe.node_count();

  EXPECT_CLOSE(sys.zone_area_m2.sum(), 2 * kPi * kBoreRadius_m * kLength_m, rel(1e-12));
  const Eigen::Vector4d ambient(333.15, 300.0, 320.0, 320.0);
  Eigen::VectorXd u(8);
  u << 1e4, 2e4, 0.0, 5e3, 3e4, 0.0, 1e4, 7e3;
  bcs.inner.flux_node_W_per_m2 = nodal_from_zones(zmap, u);
  fe.set_bcs(bcs);
  const Eigen::VectorXd f = sys.ambient_load_W_per_K * ambient + sys.zone_flux_load_m2 * u;
  const Eigen::SparseMatrix<double> k = sys.conduction_W_per_K + sys.convection_W_per_K;
  // K·1 = 0 (conduction of a uniform field) and H·1 = the ambient-load columns summed.
  EXPECT_LT((sys.conduction_W_per_K * Eigen::VectorXd::Ones(n)).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(
      (sys.convection_W_per_K * Eigen::VectorXd::Ones(n) - sys.ambient_load_W_per_K.rowwise().sum())
          .cwiseAbs()
          .maxCoeff(),
      1e-12);

  // Backward Euler with the linearised matrices vs CylinderThermalFe::step.
  const double dt = 0.5;
  const Eigen::VectorXd t0 = Eigen::VectorXd::Constant(n, 310.0);
  Eigen::SparseMatrix<double> a = k + sys.capacity_J_per_K / dt;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(a);
  const Eigen::VectorXd t1_lin = ldlt.solve(Eigen::VectorXd(f + sys.capacity_J_per_K * t0 / dt));
  const Eigen::VectorXd t1_fe = fe.step(t0, dt);
  EXPECT_LT((t1_lin - t1_fe).cwiseAbs().maxCoeff(), 1e-9) << "one backward-Euler step";

  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ks(k);
  const Eigen::VectorXd ss_lin = ks.solve(f);
  const Eigen::VectorXd ss_fe = fe.solve_steady(Eigen::VectorXd::Constant(n, 330.0));
  EXPECT_LT((ss_lin - ss_fe).cwiseAbs().maxCoeff(), 1e-8) << "steady state";
  std::printf("linearise: BE step max |Δ| %.2e K, steady max |Δ| %.2e K (T %.1f..%.1f K)\n",
              (t1_lin - t1_fe).cwiseAbs().maxCoeff(), (ss_lin - ss_fe).cwiseAbs().maxCoeff(),
              ss_fe.minCoeff(), ss_fe.maxCoeff());
}

// ---------------------------------------------------------------------------------------------
TEST(ThermalRom, FullOrderModelIsTheExactSolutionAndBackwardEulerConvergesToIt) {
  const CylinderGeometry g{kBoreRadius_m, kOuterRadius_m, kLength_m, 8, 4, 2};  // 120 nodes
  ThermalBcs bcs = engine_bcs();
  CylinderThermalFe fe(g, constant_material(30.0), bcs);
  const BoreZoneLayout zones{2, 2, 0.0, 0.0, 0.0, {}};
  ThermalRomOptions opt;
  opt.reference_temp_K = 333.15;
  opt.transform_exponent = 0.0;  // constant k: V = T exactly
  opt.step_s = 0.25;
  CameraLayout cam{2, 1, 0.0, 0.0, 0.0, 0.0, false};
  const ThermalRomOutputs outs = bore_monitoring_outputs(fe, 0.0, 0.0, 1, 1, cam);
  const ThermalRom rom = build_thermal_rom_with_order(fe, zones, outs, opt, 0);
  const int n = fe.node_count();
  ASSERT_EQ(rom.order, n) << "N <= full_node_limit: the intermediate model is the full system";

  // Dense reference: C dT/dt = −(K + H) T + F, T(t) = T∞ + e^(−C⁻¹(K+H) t)(T0 − T∞).
  const std::vector<int> zmap = bore_zone_map(fe, zones);
  const ThermalLinearSystem sys = fe.linearise(333.15, zmap, 4);
  const Eigen::MatrixXd kh = Eigen::MatrixXd(sys.conduction_W_per_K + sys.convection_W_per_K);
  const Eigen::VectorXd c = sys.capacity_J_per_K.diagonal();
  const Eigen::VectorXd u = (Eigen::VectorXd(4) << 2e4, 0.0, 5e3, 1e4).finished();
  const Eigen::VectorXd f = sys.ambient_load_W_per_K * rom.ambient_K + sys.zone_flux_load_m2 * u;
  const Eigen::VectorXd t_inf = kh.ldlt().solve(f);
  const Eigen::MatrixXd a = -(c.cwiseInverse().asDiagonal() * kh);
  const double t0 = 300.0;
  const auto exact = [&](double t) {
    return Eigen::VectorXd(t_inf + (a * t).exp() * (Eigen::VectorXd::Constant(n, t0) - t_inf));
  };

  Eigen::VectorXd z = rom_uniform_state(rom, t0);
  double worst = 0.0;
  for (int k = 1; k <= 40; ++k) {
    z = rom_step(rom, z, u);
    if (k % 10 == 0) {
      const Eigen::VectorXd field = rom_field_K(rom, z);
      worst = std::max(worst, (field - exact(k * opt.step_s)).cwiseAbs().maxCoeff());
    }
  }
  std::printf("full order (%d): max |ROM − expm| over 10 s = %.2e K (rise %.1f K)\n", n, worst,
              (t_inf.array() - t0).abs().maxCoeff());
  EXPECT_LT(worst, 1e-8);

  // The FE's backward Euler at Δt, Δt/2, Δt/4 converges to the same solution, first order.
  bcs.inner.flux_node_W_per_m2 = nodal_from_zones(zmap, u);
  fe.set_bcs(bcs);
  const double t_end = 10.0;
  std::vector<double> err;
  for (int steps : {20, 40, 80}) {
    Eigen::VectorXd t = Eigen::VectorXd::Constant(n, t0);
    for (int k = 0; k < steps; ++k) t = fe.step(t, t_end / steps);
    err.push_back((t - exact(t_end)).cwiseAbs().maxCoeff());
  }
  std::printf("FE backward Euler vs expm at 10 s: %.3e, %.3e, %.3e K (ratios %.2f, %.2f)\n", err[0],
              err[1], err[2], err[0] / err[1], err[1] / err[2]);
  EXPECT_CLOSE(err[0] / err[1], 2.0, abs(0.2));
  EXPECT_CLOSE(err[1] / err[2], 2.0, abs(0.2));
}

// ---------------------------------------------------------------------------------------------
TEST(ThermalRom, ReducedSteadyStateEqualsFeSteadyState) {
  const CylinderGeometry g{kBoreRadius_m, kOuterRadius_m, kLength_m, 12, 10, 3};  // 528 nodes
  ThermalBcs bcs = engine_bcs();
  CylinderThermalFe fe(g, constant_material(34.0), bcs);
  const BoreZoneLayout zones{4, 3, 0.0, 0.0, 0.0, {}};
  ThermalRomOptions opt;
  opt.transform_exponent = 0.0;
  const ThermalRom rom =
      build_thermal_rom(fe, zones, bore_monitoring_outputs(fe, 0.0, 0.0, 1, 1, full_camera()), opt);
  ASSERT_LT(rom.order, rom.intermediate_order);  // really reduced
  Eigen::VectorXd u(12);
  u << 3e4, 1e4, 0.0, 2e4, 5e3, 0.0, 0.0, 1.5e4, 4e4, 0.0, 1e3, 2e4;
  bcs.inner.flux_node_W_per_m2 = nodal_from_zones(bore_zone_map(fe, zones), u);
  fe.set_bcs(bcs);
  const Eigen::VectorXd ss = fe.solve_steady(Eigen::VectorXd::Constant(fe.node_count(), 330.0));
  const Eigen::VectorXd z_ss = rom_steady_state(rom, u);
  const Eigen::VectorXd t_rom = rom_node_temperatures_K(rom, z_ss);
  double worst = 0.0, rise = 0.0;
  for (Eigen::Index i = 0; i < t_rom.size(); ++i) {
    const int nd = rom.node_output_fe_node[static_cast<std::size_t>(i)];
    worst = std::max(worst, std::abs(t_rom[i] - ss[nd]));
    rise = std::max(rise, std::abs(ss[nd] - 300.0));
  }
  // The stepped model settles there too: 4 × 2^18 steps, 10 486 s at 10 ms (≈ 50 slowest
  // time constants; 1049 s, ≈ 5, at 1 ms).
  Eigen::VectorXd z = rom_uniform_state(rom, 330.0);
  ThermalRom rom_slow = rom;
  Eigen::MatrixXd a_big = rom.transition;
  for (int i = 0; i < 18; ++i) a_big = a_big * a_big;  // 2^18 steps
  rom_slow.transition = a_big;
  rom_slow.input = (a_big - Eigen::MatrixXd::Identity(rom.order, rom.order)) *
                   rom.system.partialPivLu().solve(rom.input_rate);
  for (int i = 0; i < 4; ++i) z = rom_step(rom_slow, z, u);
  const double settled = (rom_node_temperatures_K(rom, z) - t_rom).cwiseAbs().maxCoeff();
  std::printf(
      "steady state: order %d of %d, max |ROM − FE| %.2e K of %.1f K (steady_state_error "
      "%.1e); stepped %.0f s: %.2e K off\n",
      rom.order, rom.intermediate_order, worst, rise, rom.steady_state_error,
      4.0 * std::ldexp(rom.step_s, 18), settled);
  EXPECT_LT(worst, 1e-7 * rise);
  EXPECT_LT(settled, 1e-6 * rise);
}

// ---------------------------------------------------------------------------------------------
TEST(ThermalRom, TransformMatchesClosedFormForPiecewiseLinearConductivity) {
  const CylinderGeometry g{kBoreRadius_m, kOuterRadius_m, kLength_m, 8, 4, 2};
  const CylinderThermalFe fe(g, sapphire_material(), engine_bcs());
  ThermalRomOptions opt;
  opt.reference_temp_K = 333.15;
  opt.transform_exponent = 1.0;
  CameraLayout cam{2, 1, 0.0, 0.0, 0.0, 0.0, false};
  const ThermalRom rom = build_thermal_rom_with_order(
      fe, {2, 2, 0.0, 0.0, 0.0, {}}, bore_monitoring_outputs(fe, 0.0, 0.0, 1, 1, cam), opt, 0);
  // k linear between 273.15 (46), 373.15 (25), 673.15 K (12.6): V − T_ref = ∫ k/k_ref.
  const auto k = [](double t) {
    if (t <= 373.15) return 46.0 + (25.0 - 46.0) * (t - 273.15) / 100.0;
    return 25.0 + (12.6 - 25.0) * (t - 373.15) / 300.0;
  };
  const double k_ref = k(333.15);
  const auto segment = [&](double a, double b) { return 0.5 * (k(a) + k(b)) * (b - a); };
  const auto exact_v = [&](double t) {
    if (t <= 373.15) return 333.15 + segment(333.15, t) / k_ref;
    return 333.15 + (segment(333.15, 373.15) + segment(373.15, t)) / k_ref;
  };
  double worst_v = 0.0, worst_round = 0.0;
  for (double t = 280.0; t <= 660.0; t += 3.7) {
    worst_v = std::max(worst_v, std::abs(rom_transform_K(rom, t) - exact_v(t)));
    worst_round = std::max(worst_round, std::abs(rom_inverse_transform_K(rom, exact_v(t)) - t));
  }
  std::printf("transform p = 1: max |V − closed form| %.2e K, max |V⁻¹(V(T)) − T| %.2e K\n",
              worst_v, worst_round);
  EXPECT_LT(worst_v, 1e-3);
  EXPECT_LT(worst_round, 2e-3);
  EXPECT_CLOSE(exact_v(400.0) - 333.15, (400.0 - 333.15) * 0.86, rel(0.05));  // sanity
}

// ---------------------------------------------------------------------------------------------
// The ring heat: friction force per unit circumference f(θ, t) (N/m) times the ring speed,
// as a band at the top ring's axial position (TDC 5 mm below the cylinder top, stroke from
// the slider crank), spread to the two nearest node rows by the hat functions and divided by
// their tributary length, so the power is exact. Averaged over [t0, t1).
struct RingHeat {
  const CylinderThermalFe& fe;
  double friction_N_per_m;  // base level
  models::CrankGeometry crank{0.045, 0.1692, 0.0};
  double speed_rad_per_s{models::rpm_to_rad_per_s(1500.0)};
  double ring_tdc_z_m{0.005};

  // Scuffing spot at θ = 2 rad: friction × (1 + 3 s(t) e^(−((θ−2)/0.4)²)), s ramping 0 → 1
  // over 1–2 s and staying.
  [[nodiscard]] double friction(double theta, double t) const {
    const double s = std::clamp(t - 1.0, 0.0, 1.0);
    const double d = std::remainder(theta - 2.0, 2 * kPi);
    return friction_N_per_m * (1.0 + 0.6 * std::cos(theta) + 3.0 * s * std::exp(-d * d / 0.16));
  }

  [[nodiscard]] std::vector<double> nodal_mean(double t0, double t1, int samples) const {
    const auto& g = fe.geometry();
    std::vector<double> q(static_cast<std::size_t>(g.n_theta * (g.n_z + 1)), 0.0);
    const double dz = g.length_m / g.n_z;
    for (int s = 0; s < samples; ++s) {
      const double t = t0 + (s + 0.5) * (t1 - t0) / samples;
      const auto m =
          models::piston_motion(crank, t * speed_rad_per_s * 180.0 / kPi, speed_rad_per_s);
      const double zr = ring_tdc_z_m + m.position_m;
      const double speed = std::abs(m.velocity_m_per_s);
      const int j0 = static_cast<int>(std::floor(zr / dz));
      const double f = zr / dz - j0;
      for (int i = 0; i < g.n_theta; ++i) {
        const double p = friction(fe.node_theta_rad(i), t) * speed;  // W per m of circumference
        for (int d = 0; d < 2; ++d) {
          const int j = j0 + d;
          if (j < 0 || j > g.n_z) continue;
          const double trib = (j == 0 || j == g.n_z) ? 0.5 * dz : dz;
          q[static_cast<std::size_t>(j * g.n_theta + i)] +=
              p * (d == 0 ? 1 - f : f) / trib / samples;
        }
      }
    }
    return q;
  }
};

// Area-weighted zone means of a nodal bore flux.
Eigen::VectorXd zone_mean(const CylinderThermalFe& fe, const std::vector<int>& zmap, int zones,
                          const std::vector<double>& q) {
  const auto& g = fe.geometry();
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(zones), area = Eigen::VectorXd::Zero(zones);
  for (int j = 0; j <= g.n_z; ++j) {
    const double w = (j == 0 || j == g.n_z) ? 0.5 : 1.0;
    for (int i = 0; i < g.n_theta; ++i) {
      const int z = zmap[static_cast<std::size_t>(j * g.n_theta + i)];
      if (z < 0) continue;
      sum[z] += w * q[static_cast<std::size_t>(j * g.n_theta + i)];
      area[z] += w;
    }
  }
  return sum.cwiseQuotient(area);
}

// A synthetic stress map for the plug-in: per bore grid point the hoop and axial stresses
// of a long free cylinder, E α/(1 − ν) (T̄ − T_bore) with T̄ the area mean through the wall
// (generalised plane strain), and zero shear. Linear in T, stress-free at uniform T.
StressOutputMap hoop_stress_map(const CylinderThermalFe& fe,
                                const std::vector<std::array<int, 2>>& points) {
  StressOutputMap map;
  map.point_count = static_cast<int>(points.size());
  const auto& g = fe.geometry();
  for (const auto& p : points) {
    map.temperature_node.push_back(fe.node_index(p[0], p[1], 0));
    map.names.push_back("hoop_th" + std::to_string(p[0]) + "_z" + std::to_string(p[1]));
  }
  map.stress_Pa = [&fe, points, g](const Eigen::VectorXd& t) {
    constexpr double kModulus = 345e9 * 7.7e-6 / (1.0 - 0.27);  // E α/(1 − ν), Pa/K
    Eigen::VectorXd s(3 * static_cast<Eigen::Index>(points.size()));
    for (std::size_t k = 0; k < points.size(); ++k) {
      double num = 0.0, den = 0.0;
      for (int kr = 0; kr <= g.n_r; ++kr) {
        const double w = fe.node_radius_m(kr) * ((kr == 0 || kr == g.n_r) ? 0.5 : 1.0);
        num += w * t[fe.node_index(points[k][0], points[k][1], kr)];
        den += w;
      }
      const double sig = kModulus * (num / den - t[fe.node_index(points[k][0], points[k][1], 0)]);
      s[3 * static_cast<Eigen::Index>(k)] = sig;
      s[3 * static_cast<Eigen::Index>(k) + 1] = sig;
      s[3 * static_cast<Eigen::Index>(k) + 2] = 0.0;
    }
    return s;
  };
  return map;
}

struct RingRun {
  double rise_K{0.0};
  double bore_error_K{0.0};
  double wall_error_K{0.0}, wall_peak_K{0.0};
  double stress_error_Pa{0.0}, stress_peak_Pa{0.0};
};

TEST(ThermalRom, ReducedModelFollowsNonlinearFeOnMovingRing) {
  const auto wall_start = std::chrono::steady_clock::now();
  const CylinderGeometry g{kBoreRadius_m, kOuterRadius_m, kLength_m, 12, 10, 3};  // 528 nodes
  ThermalBcs bcs = engine_bcs();
  ThermalSolverOptions fe_opt;
  fe_opt.picard_tolerance_K = 1e-7;
  CylinderThermalFe fe(g, sapphire_material(), bcs, fe_opt);
  const BoreZoneLayout zones{4, 3, 0.0, 0.0, 0.0, {}};
  const std::vector<int> zmap = bore_zone_map(fe, zones);
  ThermalRomOutputs outs = bore_monitoring_outputs(fe, 0.0, 0.0, 1, 1, full_camera());
  // Stress outputs from the thermo-elastic FE (thermal_stress.hpp) on the same mesh: bore and
  // outer surface at mid-length round the bore, and under the scuffing spot (θ = 2 rad) near
  // TDC, where the bore is in compression and the outside in tension.
  const CylinderThermalStress stress_fe(g);
  std::vector<StressPoint> points;
  for (int i = 0; i < 12; i += 2) {
    points.push_back({i, 5, false});
    points.push_back({i, 5, true});
  }
  points.push_back({4, 2, false});
  points.push_back({4, 2, true});
  outs.stress = cylinder_stress_outputs(fe, stress_fe, points);

  const double t0_K = 333.15;
  // T_ref in the middle of the band the test covers (T0 … T0 + 40 K): the transform is
  // exact at T_ref and its error grows with the distance from it, so a guard puts T_ref
  // where accuracy matters — towards its limits, not at the cold start.
  ThermalRomOptions opt;
  opt.reference_temp_K = t0_K + 15.0;
  const RingHeat heat{fe, 3000.0};  // 3 kN/m: a scuffing-level friction (test assumption)

  // Cycle average per crank revolution (40 ms): the mesh's fastest time constant (≈ 0.25 s
  // here) spans 6 revolutions, so the within-revolution ripple is small at mesh resolution —
  // measured below as the time-resolved model (1 ms sub-steps) minus the cycle-averaged one.
  // The accuracy figures are the model at its default step (10 ms, 4 per revolution); the
  // ripple uses the same model discretised at 1 ms, which resolves the revolution.
  const double t_rev = 2 * kPi / heat.speed_rad_per_s, t_end = 3.0;
  const int revs = static_cast<int>(std::round(t_end / t_rev));
  std::vector<Eigen::VectorXd> u_rev;
  for (int k = 0; k < revs; ++k) {
    u_rev.push_back(zone_mean(fe, zmap, 12, heat.nodal_mean(k * t_rev, (k + 1) * t_rev, 200)));
  }
  // Truth: the nonlinear FE with the same zone fluxes, backward Euler at half a revolution
  // and a quarter, Richardson-extrapolated (first order: 2 T(Δt/2) − T(Δt)).
  std::vector<Eigen::VectorXd> truth(static_cast<std::size_t>(revs));
  double be_change = 0.0;
  {
    std::vector<Eigen::VectorXd> coarse;
    for (int sub : {2, 4}) {
      Eigen::VectorXd t = Eigen::VectorXd::Constant(fe.node_count(), t0_K);
      for (int k = 0; k < revs; ++k) {
        bcs.inner.flux_node_W_per_m2 = nodal_from_zones(zmap, u_rev[static_cast<std::size_t>(k)]);
        fe.set_bcs(bcs);
        for (int s = 0; s < sub; ++s) {
          ThermalSolveReport rep;
          t = fe.step(t, t_rev / sub, &rep);
          ASSERT_TRUE(rep.converged);
        }
        if (sub == 2) {
          coarse.push_back(t);
        } else {
          truth[static_cast<std::size_t>(k)] = 2 * t - coarse[static_cast<std::size_t>(k)];
          be_change =
              std::max(be_change, (t - truth[static_cast<std::size_t>(k)]).cwiseAbs().maxCoeff());
        }
      }
    }
  }
  // Model steps per revolution: a whole number at the default step and at 1 ms.
  const auto steps_per_rev = [&](const ThermalRom& rom) {
    const int n = static_cast<int>(std::round(t_rev / rom.step_s));
    EXPECT_NEAR(n * rom.step_s, t_rev, 1e-12) << rom.step_s;
    return n;
  };

  const auto run = [&](const ThermalRom& rom, bool time_resolved,
                       std::vector<Eigen::VectorXd>* out) {
    RingRun r;
    const int per_rev = steps_per_rev(rom);
    Eigen::VectorXd z = rom_uniform_state(rom, t0_K);
    for (int k = 0; k < revs; ++k) {
      for (int s = 0; s < per_rev; ++s) {
        const double t = k * t_rev + s * rom.step_s;
        z = rom_step(rom, z,
                     time_resolved ? zone_mean(fe, zmap, 12, heat.nodal_mean(t, t + rom.step_s, 2))
                                   : u_rev[static_cast<std::size_t>(k)]);
      }
      const Eigen::VectorXd temps = rom_node_temperatures_K(rom, z);
      if (out != nullptr) out->push_back(temps);
      const Eigen::VectorXd& tr = truth[static_cast<std::size_t>(k)];
      for (int i : rom.surface_outputs) {
        const int nd = rom.node_output_fe_node[static_cast<std::size_t>(i)];
        r.bore_error_K = std::max(r.bore_error_K, std::abs(temps[i] - tr[nd]));
        r.rise_K = std::max(r.rise_K, tr[nd] - t0_K);
      }
      for (std::size_t w = 0; w < rom.wall_inner_outputs.size(); ++w) {
        const int a = rom.wall_inner_outputs[w], b = rom.wall_outer_outputs[w];
        const double d_true = tr[rom.node_output_fe_node[static_cast<std::size_t>(a)]] -
                              tr[rom.node_output_fe_node[static_cast<std::size_t>(b)]];
        r.wall_peak_K = std::max(r.wall_peak_K, std::abs(d_true));
        r.wall_error_K = std::max(r.wall_error_K, std::abs(temps[a] - temps[b] - d_true));
      }
      const Eigen::VectorXd s_true = outs.stress.stress_Pa(tr);
      const Eigen::VectorXd s_rom = rom_stresses_Pa(rom, z);
      r.stress_peak_Pa = std::max(r.stress_peak_Pa, s_true.cwiseAbs().maxCoeff());
      r.stress_error_Pa = std::max(r.stress_error_Pa, (s_rom - s_true).cwiseAbs().maxCoeff());
    }
    return r;
  };

  const ThermalRom rom = build_thermal_rom(fe, zones, outs, opt);
  std::printf(
      "moving ring: %d zones, %d node outputs, intermediate %d, order %d (target %.1f %%), "
      "step %.0f ms\n",
      rom.zone_count, static_cast<int>(rom.node_output.rows()), rom.intermediate_order, rom.order,
      100 * opt.error_target, 1e3 * rom.step_s);
  std::printf("  order  step error  Hankel tail\n");
  for (const auto& e : rom.error_vs_order) {
    std::printf("  %5d  %9.2e  %11.2e\n", e.order, e.step_error, e.hankel_tail);
  }
  const RingRun main = run(rom, false, nullptr);
  ThermalRomOptions o_1ms = opt;
  o_1ms.step_s = 1e-3;
  const ThermalRom rom_1ms = build_thermal_rom_with_order(fe, zones, outs, o_1ms, rom.order);
  std::vector<Eigen::VectorXd> cycle_avg, resolved;
  (void)run(rom_1ms, false, &cycle_avg);
  (void)run(rom_1ms, true, &resolved);
  double ripple = 0.0;
  for (std::size_t k = 0; k < cycle_avg.size(); ++k) {
    ripple = std::max(ripple, (resolved[k] - cycle_avg[k]).cwiseAbs().maxCoeff());
  }
  std::printf(
      "  p = 0.5, T_ref = %.2f K: bore %.3f K of %.2f K rise (%.2f %%), wall ΔT %.3f of %.2f K "
      "(%.2f %%), stress %.2f of %.1f MPa (%.2f %%)\n",
      opt.reference_temp_K, main.bore_error_K, main.rise_K, 100 * main.bore_error_K / main.rise_K,
      main.wall_error_K, main.wall_peak_K, 100 * main.wall_error_K / main.wall_peak_K,
      main.stress_error_Pa / 1e6, main.stress_peak_Pa / 1e6,
      100 * main.stress_error_Pa / main.stress_peak_Pa);
  std::printf(
      "  truth: backward Euler Richardson correction ≤ %.3f K; ring ripple (1 ms time-resolved "
      "− cycle-averaged) ≤ %.3f K (%.2f %% of the rise)\n",
      be_change, ripple, 100 * ripple / main.rise_K);
  EXPECT_GT(main.rise_K, 30.0) << "the test must reach the k(T)-nonlinear range";
  EXPECT_LE(main.bore_error_K, 0.01 * main.rise_K);
  EXPECT_LE(main.wall_error_K, 0.015 * main.wall_peak_K);
  EXPECT_LE(main.stress_error_Pa, 0.02 * main.stress_peak_Pa);
  EXPECT_LE(ripple, 0.003 * main.rise_K) << "cycle averaging of the truth is justified";

  // The temperature-dependence scheme: transform exponents and reference temperatures.
  double err_p[3] = {0, 0, 0};
  int ip = 0;
  for (double p : {0.0, 0.5, 1.0}) {
    ThermalRomOptions o = opt;
    o.transform_exponent = p;
    const RingRun r =
        run(build_thermal_rom_with_order(fe, zones, outs, o, rom.order), false, nullptr);
    err_p[ip++] = r.bore_error_K / r.rise_K;
    std::printf("  p = %.1f: bore %.2f %%, wall ΔT %.2f %%, stress %.2f %%\n", p,
                100 * r.bore_error_K / r.rise_K, 100 * r.wall_error_K / r.wall_peak_K,
                100 * r.stress_error_Pa / r.stress_peak_Pa);
  }
  EXPECT_LT(err_p[1], err_p[0]);
  EXPECT_LT(err_p[1], err_p[2]);
  {
    ThermalRomOptions o = opt;
    o.reference_temp_K = t0_K;
    const RingRun r =
        run(build_thermal_rom_with_order(fe, zones, outs, o, rom.order), false, nullptr);
    std::printf("  p = 0.5, T_ref = T0 = %.2f K: bore %.2f %%, wall ΔT %.2f %%, stress %.2f %%\n",
                t0_K, 100 * r.bore_error_K / r.rise_K, 100 * r.wall_error_K / r.wall_peak_K,
                100 * r.stress_error_Pa / r.stress_peak_Pa);
  }
  // Error vs order against the linear intermediate model (reduction error alone).
  {
    ThermalRomOptions o = opt;
    const ThermalRom ref = build_thermal_rom_with_order(fe, zones, outs, o, 0);
    std::vector<Eigen::VectorXd> ref_t;
    Eigen::VectorXd z = rom_uniform_state(ref, t0_K);
    const int per_rev = steps_per_rev(ref);
    for (int k = 0; k < revs; ++k) {
      for (int s = 0; s < per_rev; ++s) z = rom_step(ref, z, u_rev[static_cast<std::size_t>(k)]);
      ref_t.push_back(rom_node_temperatures_K(ref, z));
    }
    std::printf("  reduction alone (vs the %d-state intermediate model):", ref.order);
    for (int order : {20, 40, 60, rom.order}) {
      const ThermalRom m = build_thermal_rom_with_order(fe, zones, outs, o, order);
      Eigen::VectorXd zz = rom_uniform_state(m, t0_K);
      double e = 0.0;
      for (int k = 0; k < revs; ++k) {
        for (int s = 0; s < per_rev; ++s) zz = rom_step(m, zz, u_rev[static_cast<std::size_t>(k)]);
        e = std::max(e, (rom_node_temperatures_K(m, zz) - ref_t[static_cast<std::size_t>(k)])
                            .cwiseAbs()
                            .maxCoeff());
      }
      std::printf(" r=%d %.3f %%", order, 100 * e / main.rise_K);
      if (order == rom.order) {
        EXPECT_LE(e, opt.error_target * main.rise_K);
      }
    }
    std::printf("\n");
  }
  std::printf("  (test wall time %.1f s)\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count());
}

// ---------------------------------------------------------------------------------------------
TEST(ThermalRomKalman, DoublingSolvesTheRiccatiEquation) {
  // Scalar case with a closed form: p = a² p − a² p² h²/(h² p + r) + q.
  {
    const double a = 0.9, h = 2.0, q = 0.5, r = 3.0;
    Eigen::MatrixXd pm =
        solve_filter_dare(Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Constant(1, 1, h),
                          Eigen::MatrixXd::Constant(1, 1, q), Eigen::MatrixXd::Constant(1, 1, r));
    // h² p² + (r − a² r − q h²) p − q r = 0.
    const double bq = r - a * a * r - q * h * h;
    const double exact = (-bq + std::sqrt(bq * bq + 4 * h * h * q * r)) / (2 * h * h);
    EXPECT_CLOSE(pm(0, 0), exact, rel(1e-12));
  }
  // The ROM's gain: against the plain Riccati difference equation iterated to convergence.
  const CylinderGeometry g{kBoreRadius_m, kOuterRadius_m, kLength_m, 12, 10, 3};
  const CylinderThermalFe fe(g, sapphire_material(), engine_bcs());
  ThermalRomOptions opt;
  const ThermalRom rom =
      build_thermal_rom(fe, {4, 3, 0.0, 0.0, 0.0, {}},
                        bore_monitoring_outputs(fe, 0.0, 0.0, 1, 1, full_camera()), opt);
  const auto [a_cam, b_cam] = [&] {
    Eigen::MatrixXd aug =
        Eigen::MatrixXd::Zero(rom.order + rom.zone_count + 4, rom.order + rom.zone_count + 4);
    const double t = rom.camera_period_steps * rom.step_s;
    aug.topLeftCorner(rom.order, rom.order) = rom.system * t;
    aug.topRightCorner(rom.order, rom.zone_count + 4) = rom.input_rate * t;
    const Eigen::MatrixXd e = aug.exp();
    return std::pair{Eigen::MatrixXd(e.topLeftCorner(rom.order, rom.order)),
                     Eigen::MatrixXd(e.block(0, rom.order, rom.order, rom.zone_count))};
  }();
  const Eigen::MatrixXd& h = rom.camera_output;
  const double t_cam = rom.camera_period_steps * rom.step_s;
  const Eigen::MatrixXd q = std::pow(rom.flux_sigma_W_per_m2, 2) * 2.0 * rom.flux_correlation_s /
                                t_cam * b_cam * b_cam.transpose() +
                            std::pow(rom.level_sigma_K_per_sqrt_s, 2) * t_cam * rom.uniform_coords *
                                rom.uniform_coords.transpose();
  const Eigen::MatrixXd r =
      std::pow(rom.camera_sigma_K, 2) * Eigen::MatrixXd::Identity(h.rows(), h.rows());
  Eigen::MatrixXd p = q;
  int it = 0;
  for (; it < 200000; ++it) {
    const Eigen::MatrixXd s = h * p * h.transpose() + r;
    const Eigen::MatrixXd next =
        a_cam * (p - p * h.transpose() * s.ldlt().solve(h * p)) * a_cam.transpose() + q;
    const double change = (next - p).norm() / next.norm();
    p = 0.5 * (next + next.transpose());
    if (change < 1e-13) break;
  }
  const Eigen::MatrixXd s = h * p * h.transpose() + r;
  const Eigen::MatrixXd gain = s.ldlt().solve(h * p).transpose();
  std::printf(
      "Kalman: order %d, %d camera zones; doubling %d steps, residual %.1e; Riccati iteration "
      "%d steps; |P − P_iter|/|P| %.1e, |K − K_iter|/|K| %.1e; closed-loop radius %.5f\n",
      rom.order, static_cast<int>(h.rows()), rom.riccati_iterations, rom.riccati_residual, it,
      (rom.prior_covariance - p).norm() / p.norm(), (rom.kalman_gain - gain).norm() / gain.norm(),
      rom.closed_loop_radius);
  EXPECT_LT(rom.riccati_residual, 1e-10);
  EXPECT_LT((rom.prior_covariance - p).norm(), 1e-8 * p.norm());
  EXPECT_LT((rom.kalman_gain - gain).norm(), 1e-7 * gain.norm());
  EXPECT_LT(rom.closed_loop_radius, 1.0);
  const Eigen::MatrixXd closed =
      a_cam * (Eigen::MatrixXd::Identity(rom.order, rom.order) - gain * h);
  EXPECT_LT(closed.eigenvalues().cwiseAbs().maxCoeff(), 1.0);
}

TEST(ThermalRomKalman, CameraCorrectionConvergesFromAWrongInitialState) {
  const CylinderGeometry g{kBoreRadius_m, kOuterRadius_m, kLength_m, 12, 10, 3};
  ThermalBcs bcs = engine_bcs();
  CylinderThermalFe fe(g, sapphire_material(), bcs);
  const BoreZoneLayout zones{4, 3, 0.0, 0.0, 0.0, {}};
  const std::vector<int> zmap = bore_zone_map(fe, zones);
  ThermalRomOptions opt;
  opt.reference_temp_K = 348.15;
  const ThermalRom rom =
      build_thermal_rom(fe, zones, bore_monitoring_outputs(fe, 0.0, 0.0, 1, 1, full_camera()), opt);
  const ThermalRomOnline online(rom);
  models::SapphireRiskModel est(online.view()), open_loop(online.view());
  ASSERT_EQ(est.status(), models::SapphireStatus::kOk);

  const double t0_K = 333.15, wrong_K = t0_K + 15.0;
  ASSERT_EQ(est.reset(wrong_K), models::SapphireStatus::kOk);
  ASSERT_EQ(open_loop.reset(wrong_K), models::SapphireStatus::kOk);
  const RingHeat heat{fe, 1500.0};
  const double t_cam = rom.camera_period_steps * rom.step_s;  // 40 ms
  std::mt19937_64 rng = ringguard::test::test_rng();
  std::normal_distribution<double> noise(0.0, rom.camera_sigma_K);
  Eigen::VectorXd t = Eigen::VectorXd::Constant(fe.node_count(), t0_K);
  const int n_cam = static_cast<int>(rom.camera_names.size());
  std::vector<double> y(static_cast<std::size_t>(n_cam));
  std::vector<std::uint8_t> valid(static_cast<std::size_t>(n_cam), 1);
  valid[5] = 0;  // one zone dropped out for the whole run
  double err_start = 0.0, err_end = 0.0, err_open = 0.0, err_dropped = 0.0;
  double sum2 = 0.0, var = 0.0;
  int count = 0;
  const Eigen::MatrixXd posterior =
      (Eigen::MatrixXd::Identity(rom.order, rom.order) - rom.kalman_gain * rom.camera_output) *
      rom.prior_covariance;
  const int frames = 75;  // 3 s
  for (int f = 0; f < frames; ++f) {
    const Eigen::VectorXd u =
        zone_mean(fe, zmap, 12, heat.nodal_mean(f * t_cam, (f + 1) * t_cam, 100));
    bcs.inner.flux_node_W_per_m2 = nodal_from_zones(zmap, u);
    fe.set_bcs(bcs);
    t = fe.step(t, 0.5 * t_cam);
    t = fe.step(t, 0.5 * t_cam);
    const std::vector<double> uu(u.data(), u.data() + u.size());
    for (int s = 0; s < rom.camera_period_steps; ++s) {
      ASSERT_EQ(est.step(uu), models::SapphireStatus::kOk);
      ASSERT_EQ(open_loop.step(uu), models::SapphireStatus::kOk);
    }
    for (int c = 0; c < n_cam; ++c) {
      double m = 0.0;
      for (int e = rom.camera_row_begin[static_cast<std::size_t>(c)];
           e < rom.camera_row_begin[static_cast<std::size_t>(c) + 1]; ++e) {
        m += rom.camera_weight[static_cast<std::size_t>(e)] *
             t[rom.camera_fe_node[static_cast<std::size_t>(e)]];
      }
      y[static_cast<std::size_t>(c)] = m + noise(rng);
    }
    // Bore error (max and mean square) over the nodes the valid camera zones see, and over
    // the dropped zone's; the filter's own posterior σ there, from P⁺ = (I − K H) P.
    struct Err {
      double max{0.0}, sum2{0.0}, var{0.0};
      int n{0};
    };
    const auto bore_error = [&](const models::SapphireRiskModel& mdl, bool dropped) {
      Err e;
      for (int c = 0; c < n_cam; ++c) {
        if ((c == 5) != dropped) continue;
        for (int k = rom.camera_row_begin[static_cast<std::size_t>(c)];
             k < rom.camera_row_begin[static_cast<std::size_t>(c) + 1]; ++k) {
          const int nd = rom.camera_fe_node[static_cast<std::size_t>(k)];
          const auto it =
              std::find(rom.node_output_fe_node.begin(), rom.node_output_fe_node.end(), nd);
          const auto i = it - rom.node_output_fe_node.begin();
          const double d = mdl.node_temperatures_K()[static_cast<std::size_t>(i)] - t[nd];
          e.max = std::max(e.max, std::abs(d));
          e.sum2 += d * d;
          e.var += rom.node_output.row(i) * posterior * rom.node_output.row(i).transpose();
          ++e.n;
        }
      }
      return e;
    };
    if (f == 0) err_start = bore_error(est, false).max;
    ASSERT_EQ(est.correct(y, valid), models::SapphireStatus::kOk);
    if (f >= frames - 10) {  // the last 0.4 s
      const Err e = bore_error(est, false);
      err_end = std::max(err_end, e.max);
      sum2 += e.sum2;
      var += e.var;
      count += e.n;
      err_open = std::max(err_open, bore_error(open_loop, false).max);
      err_dropped = std::max(err_dropped, bore_error(est, true).max);
    }
  }
  const double rms = std::sqrt(sum2 / count), sigma = std::sqrt(var / count);
  std::printf(
      "camera correction (σ %.1f K; flux σ %.0f W/m² correlated %.1f s; level %.2f K/√s; zone 5 "
      "invalid): bore error %.2f K before the first frame; over the last 0.4 s of 3 s where the "
      "camera sees: rms %.2f K (filter's posterior σ %.2f K), max %.2f K (uncorrected max %.2f "
      "K); under the dropped zone max %.2f K; closed-loop radius %.5f per frame\n",
      rom.camera_sigma_K, rom.flux_sigma_W_per_m2, rom.flux_correlation_s,
      rom.level_sigma_K_per_sqrt_s, err_start, rms, sigma, err_end, err_open, err_dropped,
      rom.closed_loop_radius);
  EXPECT_GT(err_start, 10.0);
  EXPECT_LT(rms, 1.0);          // from 15 K
  EXPECT_LT(rms, 3.0 * sigma);  // the filter is not overconfident by more than 3×
  EXPECT_LT(err_end, 0.25 * err_open);
  EXPECT_LT(err_dropped, err_open);
}

// ---------------------------------------------------------------------------------------------
TEST(ThermalRom, OnlineModelStepsAsTheOfflineModel) {
  const CylinderGeometry g{kBoreRadius_m, kOuterRadius_m, kLength_m, 12, 10, 3};
  const CylinderThermalFe fe(g, sapphire_material(), engine_bcs());
  const BoreZoneLayout zones{4, 3, 0.0, 0.0, 0.0, {}};
  ThermalRomOutputs outs = bore_monitoring_outputs(fe, 0.0, 0.0, 2, 1, full_camera());
  outs.stress = hoop_stress_map(fe, {{0, 4}, {6, 8}});
  const ThermalRom rom = build_thermal_rom(fe, zones, outs, ThermalRomOptions{});
  const ThermalRomOnline online(rom);
  models::SapphireRiskModel m(online.view());
  ASSERT_EQ(m.status(), models::SapphireStatus::kOk);
  ASSERT_EQ(m.reset(320.0), models::SapphireStatus::kOk);
  Eigen::VectorXd z = rom_uniform_state(rom, 320.0);
  std::vector<double> u(12);
  double worst_t = 0.0, worst_s = 0.0;
  for (int k = 0; k < 500; ++k) {
    for (int i = 0; i < 12; ++i)
      u[static_cast<std::size_t>(i)] = 2e4 * (1 + std::sin(0.01 * k + i));
    ASSERT_EQ(m.step(u), models::SapphireStatus::kOk);
    z = rom_step(rom, z, Eigen::Map<const Eigen::VectorXd>(u.data(), 12));
  }
  const Eigen::VectorXd t_off = rom_node_temperatures_K(rom, z);
  const Eigen::VectorXd s_off = rom_stresses_Pa(rom, z);
  for (Eigen::Index i = 0; i < t_off.size(); ++i) {
    worst_t = std::max(worst_t,
                       std::abs(m.node_temperatures_K()[static_cast<std::size_t>(i)] - t_off[i]));
  }
  for (Eigen::Index i = 0; i < s_off.size(); ++i) {
    worst_s = std::max(worst_s, std::abs(m.stresses_Pa()[static_cast<std::size_t>(i)] - s_off[i]));
  }
  EXPECT_LT(worst_t, 1e-9);
  EXPECT_LT(worst_s, 1e-3);
}

// ---------------------------------------------------------------------------------------------
template <class F>
void expect_invalid(F&& f, const char* needle) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one naming " << needle;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::strstr(e.what(), needle), nullptr) << e.what();
  }
}

TEST(ThermalRom, RejectsBadInput) {
  const CylinderGeometry g{kBoreRadius_m, kOuterRadius_m, kLength_m, 8, 4, 2};
  const CylinderThermalFe fe(g, sapphire_material(), engine_bcs());
  const ThermalRomOutputs outs =
      bore_monitoring_outputs(fe, 0.0, 0.0, 1, 1, {2, 1, 0, 0, 0, 0, false});
  const BoreZoneLayout zones{2, 2, 0.0, 0.0, 0.0, {}};
  const auto with = [&](auto edit) {
    ThermalRomOptions o;
    edit(o);
    return [=, &fe] { (void)build_thermal_rom_with_order(fe, zones, outs, o, 0); };
  };
  expect_invalid(with([](ThermalRomOptions& o) { o.step_s = 0.0; }), "step_s");
  expect_invalid(with([](ThermalRomOptions& o) { o.transform_exponent = 1.5; }),
                 "transform_exponent");
  expect_invalid(with([](ThermalRomOptions& o) { o.reference_temp_K = NAN; }), "reference_temp_K");
  expect_invalid(with([](ThermalRomOptions& o) { o.camera_sigma_K = -1.0; }), "camera_sigma_K");
  expect_invalid(with([](ThermalRomOptions& o) {
                   o.candidate_orders = {20, 10};
                 }),
                 "candidate_orders[1]");
  expect_invalid(with([](ThermalRomOptions& o) {
                   o.krylov_shifts_per_s = {0.0, -1.0};
                 }),
                 "krylov_shifts_per_s[1]");
  expect_invalid(
      [&] {
        (void)bore_zone_map(fe, {20, 1, 0.0, 0.0, 0.0, {}});
      },
      "contains no bore node");
  expect_invalid([&] { (void)bore_zone_map(fe, {0, 1, 0.0, 0.0, 0.0, {}}); }, "n_theta");
  ThermalRomOutputs bad = outs;
  bad.surface_nodes.push_back(fe.node_count());
  expect_invalid(
      [&] { (void)build_thermal_rom_with_order(fe, zones, bad, ThermalRomOptions{}, 0); },
      "surface node");
  bad = outs;
  bad.camera = {9, 1, 0, 0, 0, 0, false};
  expect_invalid(
      [&] { (void)build_thermal_rom_with_order(fe, zones, bad, ThermalRomOptions{}, 0); },
      "camera zone");
  bad = outs;
  bad.stress.point_count = 1;
  expect_invalid(
      [&] { (void)build_thermal_rom_with_order(fe, zones, bad, ThermalRomOptions{}, 0); },
      "stress.stress_Pa is empty");
  std::vector<int> zmap(static_cast<std::size_t>(8 * 5), 0);
  zmap[3] = 7;
  expect_invalid([&] { (void)fe.linearise(333.15, zmap, 2); }, "bore_zone_of_node[3]");
  expect_invalid([&] { (void)fe.linearise(-1.0, zmap, 8); }, "reference_temp_K");
  ThermalSolverOptions consistent;
  consistent.capacity = CapacityMatrix::kConsistent;
  const CylinderThermalFe fe_c(g, sapphire_material(), engine_bcs(), consistent);
  expect_invalid(
      [&] { (void)build_thermal_rom_with_order(fe_c, zones, outs, ThermalRomOptions{}, 0); },
      "lumped");
}

}  // namespace
