// The hollow-cylinder heat-conduction FE (offline/thermal_fe.hpp) against solutions it did
// not produce:
//  - steady radial conduction through the wall with a film on each side: the series
//    thermal resistance 1/(2π r_i h_i) + ln(r_o/r_i)/(2π k) + 1/(2π r_o h_o) per unit length
//    and the logarithmic profile, at two radial mesh densities (second-order convergence);
//  - transient, thin wall (Biot ≈ 2e-3, ends adiabatic): the lumped-capacitance exponential
//    T∞ + (T0 − T∞) exp(−t/τ), τ = ρc V/(h A), for lumped and consistent capacity;
//  - transient, thick wall of large radius under a constant bore flux q0 at short times: the
//    semi-infinite-solid surface rise 2 q0 √(α t/π)/k;
//  - circumferential conduction: bore flux q1 cos(2θ), outer film: the annulus solution
//    (A r² + B r⁻²) cos 2θ, at two θ mesh densities;
//  - energy balance: at steady state the prescribed friction heat in equals the convective
//    heat out, and a uniform flux integrates to q0 · 2π r_i L;
//  - k(T) = k0 (1 + β (T − T0)): the Kirchhoff transform U = ∫ k/k0 dT is logarithmic in r;
//  - bad input rejected with std::invalid_argument naming the value.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "ringguard/offline/thermal_fe.hpp"
#include "tolerance.hpp"

namespace {

using ringguard::offline::CapacityMatrix;
using ringguard::offline::CylinderGeometry;
using ringguard::offline::CylinderThermalFe;
using ringguard::offline::LinearTable1d;
using ringguard::offline::ThermalBcs;
using ringguard::offline::ThermalMaterial;
using ringguard::offline::ThermalSolveReport;
using ringguard::offline::ThermalSolverOptions;
using ringguard::test::abs;
using ringguard::test::rel;

constexpr double kPi = std::numbers::pi;

ThermalMaterial constant_material(double k_W_per_mK, double rho_c_J_per_m3K) {
  return ThermalMaterial{[k_W_per_mK](double) { return k_W_per_mK; },
                         [rho_c_J_per_m3K](double) { return rho_c_J_per_m3K; }};
}

// Steady radial case: bore film (T∞ = 400 K, h_i) and outer film (300 K, 500 W/m²K), ends
// adiabatic. Returns the largest nodal error as a fraction of the overall difference 100 K.
double radial_error(int n_r) {
  const double ri = 0.0455, ro = 0.0555, k = 30.0, hi = 1e8, ho = 500.0;
  const double ti = 400.0, to = 300.0;
  ThermalBcs bcs;
  bcs.inner.convection = {hi, ti};
  bcs.outer = {ho, to};
  const CylinderThermalFe fe({ri, ro, 0.02, 8, 2, n_r}, constant_material(k, 3e6), bcs);
  const Eigen::VectorXd t = fe.solve_steady(Eigen::VectorXd::Constant(fe.node_count(), 350.0));
  const double r_inner = 1.0 / (2 * kPi * ri * hi);
  const double r_total = r_inner + std::log(ro / ri) / (2 * kPi * k) + 1.0 / (2 * kPi * ro * ho);
  const double q_per_m = (ti - to) / r_total;  // W/m
  double err = 0.0;
  for (int kr = 0; kr <= n_r; ++kr) {
    const double r = fe.node_radius_m(kr);
    const double exact = ti - q_per_m * (r_inner + std::log(r / ri) / (2 * kPi * k));
    for (int j = 0; j <= 2; ++j) {
      for (int i = 0; i < 8; ++i) {
        err = std::max(err, std::abs(t[fe.node_index(i, j, kr)] - exact) / (ti - to));
      }
    }
  }
  return err;
}

TEST(ThermalFe, SteadyRadialConductionMatchesLogProfileAndConverges) {
  const double e_coarse = radial_error(2);
  const double e_fine = radial_error(8);
  std::printf("radial steady: max nodal error / ΔT = %.3e (n_r = 2), %.3e (n_r = 8), ratio %.1f\n",
              e_coarse, e_fine, e_coarse / e_fine);
  EXPECT_LE(e_fine, 0.005);
  EXPECT_GT(e_coarse / e_fine, 10.0);  // second order: 16 for halving twice
}

// Thin wall, film on bore and outside, ends adiabatic (so no axial fin effect): Bi = h·t/k
// ≈ 1.7e-3 through the wall, so T stays uniform. Backward Euler at Δt = τ/200 is expected to
// lag the exponential by ≈ 1e-3 of (T0 − T∞); the bound is 0.5 %.
void lumped_capacitance_case(CapacityMatrix capacity) {
  const double ri = 0.045, ro = 0.046, len = 0.05, k = 30.0, rho_c = 3980.0 * 780.0, h = 50.0;
  const double t0 = 450.0, t_inf = 300.0;
  ThermalBcs bcs;
  bcs.inner.convection = {h, t_inf};
  bcs.outer = {h, t_inf};
  ThermalSolverOptions opt;
  opt.capacity = capacity;
  const CylinderThermalFe fe({ri, ro, len, 12, 3, 2}, constant_material(k, rho_c), bcs, opt);
  const double volume = kPi * (ro * ro - ri * ri) * len;
  const double area = 2 * kPi * (ri + ro) * len;
  const double tau_s = rho_c * volume / (h * area);
  const int steps_per_tau = 200;
  const double dt = tau_s / steps_per_tau;
  Eigen::VectorXd t = Eigen::VectorXd::Constant(fe.node_count(), t0);
  for (int n = 1; n <= 2 * steps_per_tau; ++n) {
    ThermalSolveReport rep;
    t = fe.step(t, dt, &rep);
    ASSERT_TRUE(rep.converged);
    if (n % (steps_per_tau / 2) == 0) {
      const double time = n * dt;
      const double exact = t_inf + (t0 - t_inf) * std::exp(-time / tau_s);
      const double err = (t.maxCoeff() - exact) / (t0 - t_inf);
      const double err_min = (t.minCoeff() - exact) / (t0 - t_inf);
      std::printf("lumped capacitance (%s): t/τ = %.1f, error / (T0 − T∞) = %+.2e .. %+.2e\n",
                  capacity == CapacityMatrix::kLumped ? "lumped C" : "consistent C", time / tau_s,
                  err_min, err);
      EXPECT_CLOSE(t.maxCoeff(), exact, abs(0.005 * (t0 - t_inf)));
      EXPECT_CLOSE(t.minCoeff(), exact, abs(0.005 * (t0 - t_inf)));
    }
  }
}

TEST(ThermalFe, ThinWallCoolsAsLumpedCapacitance) {
  lumped_capacitance_case(CapacityMatrix::kLumped);
  lumped_capacitance_case(CapacityMatrix::kConsistent);
}

TEST(ThermalFe, ThickWallSurfaceFluxMatchesSemiInfiniteSolid) {
  // r_i = 1 m makes the bore nearly flat over the penetration depth √(αt) ≈ 5 mm.
  const double ri = 1.0, wall = 0.02, k = 46.0, rho_c = 3980.0 * 780.0, q0 = 1e5, t0 = 300.0;
  ThermalBcs bcs;
  bcs.inner.flux_node_W_per_m2.assign(3 * 2, q0);
  const CylinderThermalFe fe({ri, ri + wall, 0.01, 3, 1, 80}, constant_material(k, rho_c), bcs);
  const double alpha = k / rho_c;
  const double t_end = 2.0, dt = t_end / 400;
  Eigen::VectorXd t = Eigen::VectorXd::Constant(fe.node_count(), t0);
  for (int n = 1; n <= 400; ++n) {
    t = fe.step(t, dt);
    if (n % 100 == 0) {
      const double time = n * dt;
      const double exact = 2 * q0 * std::sqrt(alpha * time / kPi) / k;
      const double rise = t[fe.node_index(0, 0, 0)] - t0;
      std::printf("semi-infinite flux: t = %.2f s, surface rise %.4f K vs %.4f K (%+.2f %%)\n",
                  time, rise, exact, 100 * (rise - exact) / exact);
      if (n >= 200) {
        EXPECT_CLOSE(rise, exact, rel(0.02));
      }
    }
  }
}

// Bore flux q1 cos(nθ) (zero mean), outer film h_o to 300 K, ends adiabatic: T − 300 K =
// f(r) cos nθ with f = A rⁿ + B r⁻ⁿ, k f'(r_i) = −q1, −k f'(r_o) = h_o f(r_o). Returns the
// largest nodal error as a fraction of max |f|.
double circumferential_error(int n_theta) {
  const double ri = 0.0455, ro = 0.0555, k = 30.0, ho = 400.0, q1 = 5e4;
  const int n = 2, n_r = 8;
  ThermalBcs bcs;
  bcs.outer = {ho, 300.0};
  for (int j = 0; j <= 1; ++j) {
    for (int i = 0; i < n_theta; ++i) {
      bcs.inner.flux_node_W_per_m2.push_back(q1 * std::cos(n * 2 * kPi * i / n_theta));
    }
  }
  const CylinderThermalFe fe({ri, ro, 0.01, n_theta, 1, n_r}, constant_material(k, 3e6), bcs);
  const Eigen::VectorXd t = fe.solve_steady(Eigen::VectorXd::Constant(fe.node_count(), 300.0));
  // Rows: k f'(ri) = −q1; k f'(ro) + ho f(ro) = 0.
  Eigen::Matrix2d m;
  m << k * n * std::pow(ri, n - 1), -k * n * std::pow(ri, -n - 1),
      k * n * std::pow(ro, n - 1) + ho * std::pow(ro, n),
      -k * n * std::pow(ro, -n - 1) + ho * std::pow(ro, -n);
  const Eigen::Vector2d ab = m.fullPivLu().solve(Eigen::Vector2d(-q1, 0.0));
  const auto f = [&](double r) { return ab[0] * std::pow(r, n) + ab[1] * std::pow(r, -n); };
  const double f_max = std::max(std::abs(f(ri)), std::abs(f(ro)));
  double err = 0.0;
  for (int kr = 0; kr <= n_r; ++kr) {
    for (int i = 0; i < n_theta; ++i) {
      const double exact = 300.0 + f(fe.node_radius_m(kr)) * std::cos(n * fe.node_theta_rad(i));
      err = std::max(err, std::abs(t[fe.node_index(i, 0, kr)] - exact) / f_max);
    }
  }
  return err;
}

TEST(ThermalFe, CircumferentialConductionMatchesAnnulusSolution) {
  const double e_coarse = circumferential_error(24);
  const double e_fine = circumferential_error(48);
  std::printf(
      "circumferential cos 2θ: max nodal error / max|ΔT| = %.3e (n_theta = 24), "
      "%.3e (n_theta = 48), ratio %.1f\n",
      e_coarse, e_fine, e_coarse / e_fine);
  EXPECT_LE(e_fine, 0.005);
  EXPECT_GT(e_coarse / e_fine, 3.0);  // second order: 4 for halving
}

TEST(ThermalFe, SteadyFrictionHeatInEqualsConvectionOut) {
  const int nth = 24, nz = 6;
  const double ri = 0.0455, ro = 0.0555, len = 0.08;
  ThermalBcs bcs;
  bcs.inner.convection = {0.0, 360.0};
  bcs.outer = {300.0, 300.0};
  bcs.end_z0 = {50.0, 320.0};
  bcs.end_zL = {80.0, 330.0};
  for (int j = 0; j <= nz; ++j) {
    for (int i = 0; i < nth; ++i) {
      const double th = 2 * kPi * i / nth, z = len * j / nz;
      bcs.inner.flux_node_W_per_m2.push_back(2e4 * (1 + 0.5 * std::cos(th)) * std::exp(-z / 0.02));
      bcs.inner.h_node_W_per_m2K.push_back(200.0 + 100.0 * std::sin(th));
    }
  }
  const CylinderThermalFe fe({ri, ro, len, nth, nz, 4}, ringguard::offline::sapphire_material(),
                             bcs);
  ThermalSolveReport rep;
  const Eigen::VectorXd t =
      fe.solve_steady(Eigen::VectorXd::Constant(fe.node_count(), 330.0), &rep);
  EXPECT_TRUE(rep.converged);
  const auto flows = fe.heat_flows(t);
  std::printf(
      "energy balance: in %.6f W, out %.6f W (inner %.3f, outer %.3f, ends %.3f, %.3f), "
      "T %.2f..%.2f K, %d Picard iterations\n",
      flows.flux_in_W, flows.convection_out_total_W(), flows.convection_out_inner_W,
      flows.convection_out_outer_W, flows.convection_out_end_z0_W, flows.convection_out_end_zL_W,
      t.minCoeff(), t.maxCoeff(), rep.iterations);
  EXPECT_GT(flows.flux_in_W, 10.0);
  EXPECT_CLOSE(flows.convection_out_total_W(), flows.flux_in_W, rel(1e-8));

  // Uniform flux: the bore area is exact in this formulation.
  ThermalBcs uni;
  uni.outer = {300.0, 300.0};
  uni.inner.flux_node_W_per_m2.assign(static_cast<std::size_t>(nth * (nz + 1)), 1e4);
  const CylinderThermalFe fe_u({ri, ro, len, nth, nz, 2}, ringguard::offline::sapphire_material(),
                               uni);
  const auto f_u = fe_u.heat_flows(Eigen::VectorXd::Constant(fe_u.node_count(), 300.0));
  EXPECT_CLOSE(f_u.flux_in_W, 1e4 * 2 * kPi * ri * len, rel(1e-12));
  EXPECT_CLOSE(f_u.convection_out_total_W(), 0.0, abs(1e-12));
}

TEST(ThermalFe, TemperatureDependentConductivityMatchesKirchhoffTransform) {
  const double ri = 0.0455, ro = 0.0555, k0 = 46.0, beta = -0.004, tref = 300.0;
  const double ti = 400.0, to = 300.0;
  ThermalBcs bcs;
  bcs.inner.convection = {1e9, ti};
  bcs.outer = {1e9, to};
  const ThermalMaterial mat{[=](double t) { return k0 * (1 + beta * (t - tref)); },
                            [](double) { return 3e6; }};
  const int n_r = 16;
  const CylinderThermalFe fe({ri, ro, 0.02, 8, 1, n_r}, mat, bcs);
  ThermalSolveReport rep;
  const Eigen::VectorXd t =
      fe.solve_steady(Eigen::VectorXd::Constant(fe.node_count(), 350.0), &rep);
  ASSERT_TRUE(rep.converged);
  const auto kirchhoff = [=](double temp) {
    return (temp - tref) + 0.5 * beta * (temp - tref) * (temp - tref);
  };
  const auto inverse = [=](double u) { return tref + (std::sqrt(1 + 2 * beta * u) - 1) / beta; };
  double err = 0.0, nonlinear_effect = 0.0;
  for (int kr = 0; kr <= n_r; ++kr) {
    const double r = fe.node_radius_m(kr);
    const double s = std::log(r / ri) / std::log(ro / ri);
    const double exact = inverse(kirchhoff(ti) + s * (kirchhoff(to) - kirchhoff(ti)));
    const double linear_k = ti + s * (to - ti);
    nonlinear_effect = std::max(nonlinear_effect, std::abs(exact - linear_k) / (ti - to));
    for (int i = 0; i < 8; ++i) {
      err = std::max(err, std::abs(t[fe.node_index(i, 1, kr)] - exact) / (ti - to));
    }
  }
  std::printf(
      "k(T) Kirchhoff: max error / ΔT = %.3e (n_r = %d, %d Picard iterations); "
      "k(T) shifts the profile by up to %.3f of ΔT\n",
      err, n_r, rep.iterations, nonlinear_effect);
  EXPECT_LE(err, 0.005);
  EXPECT_GT(nonlinear_effect, 10 * 0.005);  // the test sees k(T)
}

TEST(ThermalFe, LinearTableInterpolatesAndClamps) {
  const LinearTable1d k({273.15, 373.15, 673.15}, {46.0, 25.0, 12.6});
  EXPECT_CLOSE(k(323.15), 35.5, rel(1e-12));
  EXPECT_CLOSE(k(523.15), 18.8, rel(1e-12));
  EXPECT_CLOSE(k(200.0), 46.0, rel(0.0));
  EXPECT_CLOSE(k(900.0), 12.6, rel(0.0));
}

template <class F>
void expect_invalid(F&& f, const char* needle) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one naming " << needle;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::strstr(e.what(), needle), nullptr) << e.what();
  }
}

TEST(ThermalFe, RejectsBadInput) {
  const auto mat = constant_material(30.0, 3e6);
  ThermalBcs ok;
  ok.outer = {100.0, 300.0};
  const CylinderGeometry g{0.045, 0.055, 0.05, 8, 2, 2};
  auto with = [&](auto edit) {
    CylinderGeometry gg = g;
    edit(gg);
    return [=] { CylinderThermalFe fe(gg, mat, ok); };
  };
  expect_invalid(with([](CylinderGeometry& x) { x.inner_radius_m = 0.0; }), "inner_radius_m");
  expect_invalid(with([](CylinderGeometry& x) { x.outer_radius_m = 0.04; }), "outer_radius_m");
  expect_invalid(with([](CylinderGeometry& x) { x.length_m = -1.0; }), "length_m");
  expect_invalid(with([](CylinderGeometry& x) { x.length_m = NAN; }), "length_m");
  expect_invalid(with([](CylinderGeometry& x) { x.n_theta = 2; }), "n_theta");
  expect_invalid(with([](CylinderGeometry& x) { x.n_z = 0; }), "n_z");
  expect_invalid(with([](CylinderGeometry& x) { x.n_r = 0; }), "n_r");
  expect_invalid([&] { CylinderThermalFe fe(g, ThermalMaterial{}, ok); }, "conductivity");

  ThermalBcs bad = ok;
  bad.outer.h_W_per_m2K = -1.0;
  expect_invalid([&] { CylinderThermalFe fe(g, mat, bad); }, "outer.h_W_per_m2K");
  bad = ok;
  bad.inner.flux_node_W_per_m2.assign(5, 1.0);  // needs 8·3 = 24
  expect_invalid([&] { CylinderThermalFe fe(g, mat, bad); }, "inner.flux_node_W_per_m2");
  bad = ok;
  bad.inner.h_node_W_per_m2K.assign(24, 10.0);
  bad.inner.h_node_W_per_m2K[7] = NAN;
  expect_invalid([&] { CylinderThermalFe fe(g, mat, bad); }, "inner.h_node_W_per_m2K[7]");

  const CylinderThermalFe fe(g, mat, ok);
  const Eigen::VectorXd t = Eigen::VectorXd::Constant(fe.node_count(), 300.0);
  expect_invalid([&] { (void)fe.step(t, 0.0); }, "dt_s");
  expect_invalid([&] { (void)fe.step(Eigen::VectorXd::Constant(3, 300.0), 1.0); }, "temps_K");
  const CylinderThermalFe adiabatic(g, mat, ThermalBcs{});
  expect_invalid([&] { (void)adiabatic.solve_steady(t); }, "adiabatic");
  const CylinderThermalFe negative_k(
      g, ThermalMaterial{[](double) { return -1.0; }, [](double) { return 3e6; }}, ok);
  expect_invalid([&] { (void)negative_k.solve_steady(t); }, "conductivity_W_per_mK");
  expect_invalid([] { LinearTable1d({300.0, 300.0}, {1.0, 2.0}); }, "strictly increasing");
  expect_invalid([] { LinearTable1d({300.0, 400.0}, {1.0, 0.0}); }, "values[1]");
}

}  // namespace
