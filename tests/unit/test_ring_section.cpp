// The ring-section solver against solutions it did not produce:
//  - smooth parabolic face, fully flooded: the closed-form pressure gradient of the
//    Reynolds equation, dp/ds = 6μU (h − h*)/h³, integrated analytically (arctan forms)
//    and then by adaptive Simpson quadrature, for half-Sommerfeld and Reynolds conditions;
//  - the infinite-width limits W = 2 μUR/h0 and 2.4475 μUR/h0;
//  - a flat face in pure squeeze, W = μ b³ V / h³; Couette friction μUb/h and film h/2;
//  - the film left behind and the friction along fine sweeps of h_min, gas pressure and
//    squeeze that move the rupture across many nodes: the closed-form flux at the rupture of
//    the parabola with edge pressures and squeeze (both conditions, with reformation), and
//    the smoothness of the error along the sweep;
//  - derivatives against central finite differences; starvation by its own definitions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "no_alloc.hpp"
#include "ringguard/models/greenwood_tripp.hpp"
#include "ringguard/models/ring_section.hpp"
#include "tolerance.hpp"

namespace {

using namespace ringguard::models;
using ringguard::test::Tolerance;

// ---------- independent reference for the smooth parabolic slider ----------
struct Parabola {
  double b, h0, delta;
  double a() const { return std::sqrt(4.0 * delta / (h0 * b * b)); }
  // ∫ dt/(1+a²t²)^n, n = 2, 3 (closed forms).
  double i2(double t) const {
    const double A = a();
    const double u = 1 + A * A * t * t;
    return t / (2 * u) + std::atan(A * t) / (2 * A);
  }
  double i3(double t) const {
    const double A = a();
    const double u = 1 + A * A * t * t;
    return t / (4 * u * u) + 3 * t / (8 * u) + 3 * std::atan(A * t) / (8 * A);
  }
  double h(double s) const {
    const double t = s - 0.5 * b;
    return h0 * (1 + a() * a() * t * t);
  }
  double j2(double s) const { return (i2(s - 0.5 * b) - i2(-0.5 * b)) / (h0 * h0); }
  double j3(double s) const { return (i3(s - 0.5 * b) - i3(-0.5 * b)) / (h0 * h0 * h0); }
  // K3(s) = ∫₀^s s'/h³ ds' (s' = t + b/2; ∫ t/(1+a²t²)³ dt = −1/(4a²(1+a²t²)²)).
  double k3(double s) const {
    const double A = a();
    auto u = [&](double x) { return 1 + A * A * (x - 0.5 * b) * (x - 0.5 * b); };
    const double odd = -(1 / (u(s) * u(s)) - 1 / (u(0) * u(0))) / (4 * A * A * h0 * h0 * h0);
    return odd + 0.5 * b * j3(s);
  }
};

double adaptive_simpson(const std::function<double(double)>& f, double a, double b, double fa,
                        double fm, double fb, double whole, double eps, int depth) {
  const double m = 0.5 * (a + b);
  const double lm = 0.5 * (a + m), rm = 0.5 * (m + b);
  const double flm = f(lm), frm = f(rm);
  const double left = (m - a) / 6 * (fa + 4 * flm + fm);
  const double right = (b - m) / 6 * (fm + 4 * frm + fb);
  if (depth <= 0 || std::abs(left + right - whole) <= 15 * eps) {
    return left + right + (left + right - whole) / 15;
  }
  return adaptive_simpson(f, a, m, fa, flm, fm, left, eps / 2, depth - 1) +
         adaptive_simpson(f, m, b, fm, frm, fb, right, eps / 2, depth - 1);
}
double integrate(const std::function<double(double)>& f, double a, double b, double eps) {
  const double fa = f(a), fb = f(b), fm = f(0.5 * (a + b));
  return adaptive_simpson(f, a, b, fa, fm, fb, (b - a) / 6 * (fa + 4 * fm + fb), eps, 50);
}

// Dimensionless load W h0²/(μ U b²) of the smooth, flooded parabola.
double reference_load(const Parabola& p, PressureBoundary bc) {
  double s_end = 0.5 * p.b;  // half-Sommerfeld: antisymmetric p, zero at the crown
  double hstar = p.j2(p.b) / p.j3(p.b);
  if (bc == PressureBoundary::kReynolds) {
    // p(s_c) = p'(s_c) = 0: J2(s_c) − h(s_c) J3(s_c) = 0 downstream of the crown.
    double lo = 0.5 * p.b, hi = p.b;
    for (int i = 0; i < 200; ++i) {
      const double m = 0.5 * (lo + hi);
      (p.j2(m) - p.h(m) * p.j3(m) > 0 ? lo : hi) = m;
    }
    s_end = 0.5 * (lo + hi);
    hstar = p.h(s_end);
  }
  auto pressure = [&](double s) { return 6.0 * (p.j2(s) - hstar * p.j3(s)); };  // per μU
  const double w = integrate(pressure, 0.0, s_end, 1e-14 * p.b / (p.h0 * p.h0));
  return w * p.h0 * p.h0 / (p.b * p.b);
}

SectionInputs smooth_inputs(double b, double delta, double u, PressureBoundary bc, int n) {
  SectionInputs in;
  in.profile = FaceProfile::barrel(b, delta);
  in.ring_velocity_m_per_s = -u;  // upstroke
  in.viscosity_Pa_s = 0.01;
  in.contact.sigma_m = 0.0;
  in.boundary = bc;
  in.nodes = n;
  return in;
}

double solver_load(double ratio, PressureBoundary bc, int n) {
  const double b = 1.5e-3, h0 = 1e-6, u = 5.0, mu = 0.01;
  RingSectionSolver solver;
  SectionResult r;
  const SectionInputs in = smooth_inputs(b, ratio * h0, u, bc, n);
  EXPECT_EQ(solver.solve_film(in, h0, r), SectionStatus::kConverged);
  return r.load_hydro_N_per_m * h0 * h0 / (mu * u * b * b);
}

class SmoothParabola : public ::testing::TestWithParam<PressureBoundary> {};

TEST_P(SmoothParabola, LoadMatchesClosedFormIntegration) {
  const PressureBoundary bc = GetParam();
  std::printf("  %s: delta/h0, reference W*, solver W* (51, 101, 201 nodes), error at 101, order\n",
              bc == PressureBoundary::kReynolds ? "Reynolds" : "half-Sommerfeld");
  for (double ratio : {0.25, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0}) {
    const double ref = reference_load(Parabola{1.5e-3, 1e-6, ratio * 1e-6}, bc);
    const double w51 = solver_load(ratio, bc, 51);
    const double w101 = solver_load(ratio, bc, 101);
    const double w201 = solver_load(ratio, bc, 201);
    const double e51 = std::abs(w51 - ref) / ref;
    const double e101 = std::abs(w101 - ref) / ref;
    const double e201 = std::abs(w201 - ref) / ref;
    const double order = std::log2(e51 / e101);
    std::printf("  %7.2f  %.6e  %.6e %.6e %.6e  %.3e  %.2f (%.2f)\n", ratio, ref, w51, w101, w201,
                e101, order, std::log2(e101 / e201));
    EXPECT_LE(e101, 5e-3) << "delta/h0 = " << ratio;
    if (bc == PressureBoundary::kHalfSommerfeld) {
      // Second order: the error falls 4× per halving of the cell.
      EXPECT_GT(order, 1.8) << "delta/h0 = " << ratio;
      EXPECT_LT(order, 2.3) << "delta/h0 = " << ratio;
    } else {
      // The rupture point snaps to a node of the complementarity solve, so the error is
      // O(Δ²) but not monotone; it must stay within the 101-node bound when refined.
      EXPECT_LE(e201, 2.5e-3) << "delta/h0 = " << ratio;
      EXPECT_LE(e51, 2e-2) << "delta/h0 = " << ratio;
    }
  }
}

TEST_P(SmoothParabola, InfiniteWidthLimit) {
  const PressureBoundary bc = GetParam();
  const double expected = bc == PressureBoundary::kReynolds ? 2.4475 : 2.0;
  const double b = 1.5e-3, h0 = 1e-6, u = 5.0, mu = 0.01;
  double prev_err = 1.0;
  for (double ratio : {1e2, 1e3, 1e4}) {
    const double delta = ratio * h0;
    const double radius = b * b / (8.0 * delta);  // h = h0 + x²/(2R)
    const double ref = reference_load(Parabola{b, h0, delta}, bc) * mu * u * b * b / (h0 * h0);
    RingSectionSolver solver;
    SectionResult r;
    ASSERT_EQ(solver.solve_film(smooth_inputs(b, delta, u, bc, 201), h0, r),
              SectionStatus::kConverged);
    const double w_solver = r.load_hydro_N_per_m * h0 / (mu * u * radius);
    const double w_ref = ref * h0 / (mu * u * radius);
    std::printf("  delta/h0 %.0e: W h0/(mu U R) reference %.5f, solver %.5f (limit %.4f)\n", ratio,
                w_ref, w_solver, expected);
    EXPECT_CLOSE(w_solver, w_ref, ringguard::test::rel(5e-3));
    const double err = std::abs(w_ref - expected) / expected;
    EXPECT_LT(err, prev_err);
    prev_err = err;
  }
  EXPECT_LT(prev_err, 2e-2);
}

INSTANTIATE_TEST_SUITE_P(BothBoundaryConditions, SmoothParabola,
                         ::testing::Values(PressureBoundary::kHalfSommerfeld,
                                           PressureBoundary::kReynolds));

TEST(RingSection, FlatFacePureSqueeze) {
  const double b = 1.2e-3, mu = 0.02, v = 2e-3;
  for (double h : {0.5e-6, 2e-6, 8e-6}) {
    SectionInputs in = smooth_inputs(b, 0.0, 0.0, PressureBoundary::kHalfSommerfeld, 101);
    in.viscosity_Pa_s = mu;
    in.squeeze_rate_m_per_s = -v;  // approaching
    RingSectionSolver solver;
    SectionResult r;
    ASSERT_EQ(solver.solve_film(in, h, r), SectionStatus::kConverged);
    EXPECT_CLOSE(r.load_hydro_N_per_m, mu * b * b * b * v / (h * h * h),
                 ringguard::test::rel(2e-4));
    // Separating: negative gauge pressure clipped, no load.
    in.squeeze_rate_m_per_s = v;
    ASSERT_EQ(solver.solve_film(in, h, r), SectionStatus::kConverged);
    EXPECT_EQ(r.load_hydro_N_per_m, 0.0);
  }
}

TEST(RingSection, FlatFaceCouetteFrictionAndFilmLeft) {
  const double b = 1.2e-3, mu = 0.02, u = 3.0, h = 2e-6;
  for (double v : {-u, u}) {
    SectionInputs in = smooth_inputs(b, 0.0, u, PressureBoundary::kReynolds, 101);
    in.ring_velocity_m_per_s = v;
    in.viscosity_Pa_s = mu;
    RingSectionSolver solver;
    SectionResult r;
    ASSERT_EQ(solver.solve_film(in, h, r), SectionStatus::kConverged);
    EXPECT_NEAR(r.load_hydro_N_per_m, 0.0, 1e-9);
    EXPECT_CLOSE(r.friction_viscous_N_per_m, mu * u * b / h, ringguard::test::rel(1e-12));
    EXPECT_CLOSE(r.film_left_m, 0.5 * h, ringguard::test::rel(1e-12));
    EXPECT_CLOSE(r.friction_power_W_per_m, mu * u * u * b / h, ringguard::test::rel(1e-12));
  }
}

// A rough, tilted, gas-loaded section with implicit squeeze: every path of the solver on.
SectionInputs rough_inputs(PressureBoundary bc) {
  SectionInputs in;
  in.profile = FaceProfile::barrel(1.5e-3, 8e-6, 0.1e-3, 2e-4);
  in.ring_velocity_m_per_s = -4.0;
  in.viscosity_Pa_s = 0.008;
  in.contact = {0.3e-6, 0.04, 2e-3, composite_modulus_Pa(210e9, 0.3, 345e9, 0.27)};
  in.boundary_friction_coefficient = 0.12;
  in.pressure_top_Pa = 2e5;
  in.pressure_bottom_Pa = 0.5e5;
  in.squeeze = SqueezeMode::kImplicit;
  in.previous_h_min_m = 1.1e-6;
  in.time_step_s = 1e-4;
  in.boundary = bc;
  return in;
}

TEST(RingSection, DerivativesMatchFiniteDifferences) {
  for (PressureBoundary bc : {PressureBoundary::kHalfSommerfeld, PressureBoundary::kReynolds}) {
    for (double v : {-4.0, 2.5}) {
      SectionInputs in = rough_inputs(bc);
      in.ring_velocity_m_per_s = v;
      RingSectionSolver solver;
      for (double h : {0.6e-6, 1.0e-6, 2.5e-6}) {
        for (double x1 : {0.0, 0.1e-3, 0.35e-3}) {
          FilmEvaluation e, ep, em;
          ASSERT_TRUE(solver.evaluate(in, h, x1, e));
          const double dh = h * 1e-6;
          ASSERT_TRUE(solver.evaluate(in, h + dh, x1, ep));
          ASSERT_TRUE(solver.evaluate(in, h - dh, x1, em));
          const Tolerance tol{1e-6 * std::abs(e.load_hydro_N_per_m) / h + 1e-3, 2e-4};
          EXPECT_CLOSE(e.d_hydro_d_h, (ep.load_hydro_N_per_m - em.load_hydro_N_per_m) / (2 * dh),
                       tol)
              << "bc " << int(bc) << " v " << v << " h " << h << " x1 " << x1;
          EXPECT_CLOSE(e.d_asperity_d_h,
                       (ep.load_asperity_N_per_m - em.load_asperity_N_per_m) / (2 * dh),
                       Tolerance(1e-3, 1e-5));
          EXPECT_CLOSE(e.d_flux_d_h, (ep.inlet_flux_m2_per_s - em.inlet_flux_m2_per_s) / (2 * dh),
                       Tolerance(1e-9, 2e-4));
          const double dx = 1e-9;
          ASSERT_TRUE(solver.evaluate(in, h, x1 + dx, ep));
          if (x1 > 0.0) {
            ASSERT_TRUE(solver.evaluate(in, h, x1 - dx, em));
          } else {
            em = e;
          }
          const double span = x1 > 0.0 ? 2 * dx : dx;
          EXPECT_CLOSE(e.d_hydro_d_x1, (ep.load_hydro_N_per_m - em.load_hydro_N_per_m) / span,
                       Tolerance(1e-3 * std::abs(e.load_hydro_N_per_m) / 1.5e-3 + 1e-2, 2e-3))
              << "bc " << int(bc) << " v " << v << " h " << h << " x1 " << x1;
          EXPECT_CLOSE(e.d_flux_d_x1, (ep.inlet_flux_m2_per_s - em.inlet_flux_m2_per_s) / span,
                       Tolerance(1e-6, 2e-3))
              << "bc " << int(bc) << " v " << v << " h " << h << " x1 " << x1;
        }
      }
    }
  }
}

TEST(RingSection, PrescribedLoadInvertsPrescribedFilm) {
  for (PressureBoundary bc : {PressureBoundary::kHalfSommerfeld, PressureBoundary::kReynolds}) {
    SectionInputs in = rough_inputs(bc);
    RingSectionSolver solver;
    for (double h : {0.45e-6, 0.9e-6, 3e-6}) {
      SectionResult film, load;
      ASSERT_EQ(solver.solve_film(in, h, film), SectionStatus::kConverged);
      in.applied_load_N_per_m = film.load_hydro_N_per_m + film.load_asperity_N_per_m;
      ASSERT_EQ(solver.solve_load(in, load), SectionStatus::kConverged) << h;
      EXPECT_CLOSE(load.h_min_m, h, ringguard::test::rel(1e-5));
      EXPECT_LE(std::abs(load.residual_rel), 1e-6);
      EXPECT_LT(load.iterations, 30);
    }
  }
}

TEST(RingSection, StarvationFollowsItsDefinition) {
  SectionInputs in = rough_inputs(PressureBoundary::kReynolds);
  in.squeeze = SqueezeMode::kExplicit;
  in.pressure_top_Pa = 0.0;
  in.pressure_bottom_Pa = 0.0;
  in.applied_load_N_per_m = 600.0;
  RingSectionSolver solver;
  SectionResult flooded;
  ASSERT_EQ(solver.solve_load(in, flooded), SectionStatus::kConverged);
  ASSERT_FALSE(flooded.starved);
  const double u = 4.0;
  // h̄ ≥ h0/2 (here: the flooded inlet flux) → identical to the flooded result.
  in.supplied_film_m = flooded.inlet_flux_m2_per_s / u * 1.0001;
  SectionResult same;
  ASSERT_EQ(solver.solve_load(in, same), SectionStatus::kConverged);
  EXPECT_EQ(same.h_min_m, flooded.h_min_m);
  EXPECT_EQ(same.x1_over_b, 0.0);
  EXPECT_EQ(same.regime, flooded.regime);

  double prev_h = flooded.h_min_m, prev_x1 = 0.0;
  for (double frac : {0.95, 0.8, 0.6, 0.4, 0.25, 0.15}) {
    in.supplied_film_m = frac * flooded.inlet_flux_m2_per_s / u;
    SectionResult r;
    ASSERT_EQ(solver.solve_load(in, r), SectionStatus::kConverged) << frac;
    EXPECT_LE(std::abs(r.residual_rel), 1e-6);
    EXPECT_TRUE(r.starved);
    EXPECT_LT(r.h_min_m, prev_h) << frac;
    EXPECT_GT(r.x1_over_b, prev_x1) << frac;
    // Continuity, eqs. (20)–(22): the film carries exactly the supplied flux U h̄ …
    EXPECT_CLOSE(r.inlet_flux_m2_per_s, u * in.supplied_film_m, ringguard::test::rel(1e-8));
    // … and, steady with a Reynolds outlet, leaves it behind on the bore.
    EXPECT_CLOSE(r.film_left_m, in.supplied_film_m, ringguard::test::rel(2e-2));
    prev_h = r.h_min_m;
    prev_x1 = r.x1_over_b;
  }
}

TEST(RingSection, SmoothSteadyPeakFilmIsTwiceTheCouetteFilm) {
  // Eq. (22): at dp/dx = 0 the flux is U h0/2, so h0 = 2q/U.
  SectionInputs in = smooth_inputs(1.5e-3, 10e-6, 5.0, PressureBoundary::kReynolds, 201);
  RingSectionSolver solver;
  SectionResult r;
  ASSERT_EQ(solver.solve_film(in, 1e-6, r), SectionStatus::kConverged);
  EXPECT_CLOSE(r.h0_m, 2.0 * r.inlet_flux_m2_per_s / 5.0, ringguard::test::rel(2e-3));
}

struct RegimeCase {
  const char* name;
  double speed, load, supply, sigma;
  Regime expected;
};

TEST(RingSection, EachOfTheFiveRegimes) {
  const std::vector<RegimeCase> cases{
      {"mid-stroke, flooded, light load", 8.0, 100.0, 0.0, 0.1e-6,
       Regime::kFullyFloodedHydrodynamic},
      {"mid-stroke, thin supply", 8.0, 100.0, 1.0e-6, 0.1e-6,
       Regime::kPartiallyFloodedHydrodynamic},
      {"near TDC, flooded, heavy load", 0.3, 2000.0, 0.0, 0.3e-6, Regime::kFullyFloodedMixed},
      {"near TDC, thin supply", 0.3, 2000.0, 0.05e-6, 0.3e-6, Regime::kPartiallyFloodedMixed},
      // Full boundary needs h_b ≥ σ(…): with φs = σ/h the Couette flux U(h − σ²/h)/2 of a film
      // near h = σ is tiny, so a film attaches on almost no oil unless the asperities alone
      // already hold the ring off at λ > 1 — a light load on an almost dry bore.
      {"near TDC, light load, dry bore", 0.3, 300.0, 0.01e-6, 0.3e-6, Regime::kFullBoundary},
  };
  for (const auto& c : cases) {
    SectionInputs in;
    in.profile = FaceProfile::barrel(1.5e-3, 6e-6);
    in.ring_velocity_m_per_s = -c.speed;
    in.viscosity_Pa_s = 0.01;
    in.contact = {c.sigma, 0.04, 1e-3, composite_modulus_Pa(210e9, 0.3, 345e9, 0.27)};
    in.applied_load_N_per_m = c.load;
    in.supplied_film_m = c.supply;
    RingSectionSolver solver;
    SectionResult r;
    ASSERT_EQ(solver.solve_load(in, r), SectionStatus::kConverged) << c.name;
    std::printf("  %-34s h_min %.3f um  h/sigma %.2f  x1/b %.3f  asperity share %.3f  -> %s\n",
                c.name, r.h_min_m * 1e6, r.h_min_m / c.sigma, r.x1_over_b,
                r.load_asperity_N_per_m / c.load, to_string(r.regime));
    EXPECT_EQ(r.regime, c.expected) << c.name;
    // The classification agrees with its definition.
    const double share_a =
        r.load_asperity_N_per_m / (r.load_asperity_N_per_m + r.load_hydro_N_per_m);
    switch (c.expected) {
      case Regime::kFullyFloodedHydrodynamic:
      case Regime::kFullyFloodedMixed:
        EXPECT_EQ(r.x1_over_b, 0.0);
        break;
      case Regime::kFullBoundary:
        EXPECT_EQ(r.load_hydro_N_per_m, 0.0);
        EXPECT_CLOSE(r.h_min_m, r.h_b_m, ringguard::test::rel(1e-5));
        break;
      default:
        EXPECT_GT(r.x1_over_b, 0.0);
    }
    if (c.expected == Regime::kFullyFloodedHydrodynamic ||
        c.expected == Regime::kPartiallyFloodedHydrodynamic) {
      EXPECT_LT(share_a, 0.01);
    }
    if (c.expected == Regime::kFullyFloodedMixed || c.expected == Regime::kPartiallyFloodedMixed) {
      EXPECT_GE(share_a, 0.01);
      EXPECT_LE(share_a, 0.99);
    }
    // Archard, eq. (1), by hand from the reported loads.
    EXPECT_CLOSE(r.bore_wear_rate_m2_per_s,
                 in.bore_wear.wear_coefficient * r.load_asperity_N_per_m * c.speed /
                     in.bore_wear.hardness_Pa,
                 ringguard::test::rel(1e-12));
    EXPECT_CLOSE(r.friction_boundary_N_per_m, 0.1 * r.load_asperity_N_per_m,
                 ringguard::test::rel(1e-12));
  }
}

TEST(RingSection, InvalidInputIsReportedNotSolved) {
  RingSectionSolver solver;
  SectionResult r;
  SectionInputs in = rough_inputs(PressureBoundary::kHalfSommerfeld);
  in.applied_load_N_per_m = 100.0;
  in.viscosity_Pa_s = std::nan("");
  EXPECT_EQ(solver.solve_load(in, r), SectionStatus::kInvalidInput);
  EXPECT_TRUE(std::isnan(r.h_min_m));
  in.viscosity_Pa_s = 0.01;
  in.nodes = 2;
  EXPECT_EQ(solver.solve_load(in, r), SectionStatus::kInvalidInput);
  in.nodes = 101;
  in.applied_load_N_per_m = -5.0;
  EXPECT_EQ(solver.solve_load(in, r), SectionStatus::kInvalidInput);
  in.applied_load_N_per_m = 100.0;
  in.viscosity_in_range = false;
  EXPECT_EQ(solver.solve_load(in, r), SectionStatus::kOutOfTableRange);
  EXPECT_GT(r.h_min_m, 0.0);
  EXPECT_EQ(solver.solve_film(in, -1e-6, r), SectionStatus::kInvalidInput);
}

TEST(RingSection, NoEquilibriumWhenFacePressureExceedsLoad) {
  SectionInputs in = smooth_inputs(1.5e-3, 5e-6, 3.0, PressureBoundary::kHalfSommerfeld, 101);
  in.pressure_top_Pa = 1e6;
  in.pressure_bottom_Pa = 1e6;
  in.applied_load_N_per_m = 100.0;  // less than 1 MPa × 1.5 mm
  RingSectionSolver solver;
  SectionResult r;
  EXPECT_EQ(solver.solve_load(in, r), SectionStatus::kNoEquilibrium);
}

TEST(RingSection, StrongSqueezeOnAThinSupplyBalancesOrReportsTheDetachmentLimit) {
  // h̄ = 0.4 µm, a ring 1.1 µm off the bore approaching fast (implicit squeeze): flooded the
  // film carries ~3 kN/m just below ~1 µm, and just above it no film attaches on the oil
  // supplied. The model then has a balanced state near h_b with a short film downstream of
  // the minimum, and the detachment limit near 1 µm. Either answer must be what it says.
  SectionInputs in = rough_inputs(PressureBoundary::kReynolds);
  in.applied_load_N_per_m = 500.0;
  in.supplied_film_m = 0.4e-6;
  RingSectionSolver solver;
  SectionResult r;
  const SectionStatus st = solver.solve_load(in, r);
  ASSERT_TRUE(st == SectionStatus::kConverged || st == SectionStatus::kDetachmentLimit)
      << to_string(st);
  EXPECT_LE(std::abs(r.residual_rel), 1e-6);
  EXPECT_TRUE(r.starved);
  if (st == SectionStatus::kConverged) {
    EXPECT_CLOSE(r.inlet_flux_m2_per_s, 4.0 * in.supplied_film_m, ringguard::test::rel(1e-8));
    EXPECT_GE(r.h_min_m, r.h_b_m);
  } else {
    SectionResult thinner, thicker;
    ASSERT_EQ(solver.solve_film(in, r.h_min_m * (1 - 1e-6), thinner), SectionStatus::kConverged);
    ASSERT_EQ(solver.solve_film(in, r.h_min_m * (1 + 1e-6), thicker), SectionStatus::kConverged);
    EXPECT_GT(thinner.load_hydro_N_per_m + thinner.load_asperity_N_per_m, 500.0);
    EXPECT_LT(thicker.load_hydro_N_per_m + thicker.load_asperity_N_per_m, 500.0);
  }
}

TEST(RingSection, FrictionIsTheViscousDissipationOverU) {
  // Smooth parabola, Reynolds conditions: friction force = ∫₀^{s_c} (μU/h + (h/2) p') ds over
  // the full film plus the partial film μU h_c/h² beyond rupture, from the closed-form p'.
  const double b = 1.5e-3, h0 = 1e-6, u = 5.0, mu = 0.01;
  for (double ratio : {2.0, 6.0, 20.0}) {
    const Parabola par{b, h0, ratio * h0};
    double lo = 0.5 * b, hi = b;
    for (int i = 0; i < 200; ++i) {
      const double m = 0.5 * (lo + hi);
      (par.j2(m) - par.h(m) * par.j3(m) > 0 ? lo : hi) = m;
    }
    const double sc = 0.5 * (lo + hi);
    const double hc = par.h(sc);
    auto full = [&](double s) {
      const double hs = par.h(s);
      return mu * u / hs + 0.5 * hs * 6.0 * mu * u * (hs - hc) / (hs * hs * hs);
    };
    auto partial = [&](double s) { return mu * u * hc / (par.h(s) * par.h(s)); };
    const double eps = 1e-10 * mu * u * b / h0;  // absolute, ~1e-10 of the result
    const double ref = integrate(full, 0.0, sc, eps) + integrate(partial, sc, b, eps);
    RingSectionSolver solver;
    SectionResult r;
    ASSERT_EQ(
        solver.solve_film(smooth_inputs(b, ratio * h0, u, PressureBoundary::kReynolds, 201), h0, r),
        SectionStatus::kConverged);
    EXPECT_CLOSE(r.friction_viscous_N_per_m, ref, ringguard::test::rel(5e-3)) << ratio;
    EXPECT_GT(r.friction_viscous_N_per_m, 0.0);
  }
}

// The film the smooth, flooded parabola leaves behind, from the closed-form solution of
// eq. (4) with edge pressures and squeeze: continuity makes the flux q(s) = q0 − ḣ s, so
// dp/ds = 12μ (U h/2 − q(s))/h³ and
//     p(s) = p_lead + 6μU J2(s) − 12μ q0 J3(s) + 12μ ḣ K3(s).
// Half-Sommerfeld, eq. (9): q0 from p(b) = p_trail, s_c the first zero of p after its peak, and
// with p_trail > 0 the film reforms at the last zero s_r before the trailing edge.
// Reynolds, eq. (10): p(s_c) = p'(s_c) = 0, i.e. q(s_c) = U h(s_c)/2 (eq. 20) — q0 = U h(s_c)/2
// + ḣ s_c — and p(s_c) = 0 fix s_c (p_trail = 0 only here: no reformation).
// The ruptured zone [s_c, s_r] carries q(s_c) unchanged (JFO: the squeeze there moves only the
// void), the reformed film changes it by its own squeeze: film_left = (q(s_c) − ḣ (b − s_r))/U.
// Friction: the shear μU/h + (h/2) p' of the full film, a partial film of fill
// min(1, 2 q(s_c)/(U h)) on [s_c, s_r].
struct ParabolaOutlet {
  double film_left_m, rupture_m, friction_N_per_m;
};
ParabolaOutlet reference_outlet(const Parabola& par, double u, double mu, double hdot,
                                double p_lead, double p_trail, PressureBoundary bc) {
  const double b = par.b;
  auto pressure = [&](double s, double q0) {
    return p_lead + 6 * mu * u * par.j2(s) - 12 * mu * q0 * par.j3(s) + 12 * mu * hdot * par.k3(s);
  };
  auto bisect = [](const std::function<double(double)>& f, double lo, double hi) {
    const bool rising = f(lo) < 0;
    for (int i = 0; i < 200; ++i) {
      const double m = 0.5 * (lo + hi);
      ((f(m) < 0) == rising ? lo : hi) = m;
    }
    return 0.5 * (lo + hi);
  };
  constexpr int kScan = 4000;
  double q0 = 0, sc = b;
  if (bc == PressureBoundary::kHalfSommerfeld) {
    q0 = (p_lead - p_trail + 6 * mu * u * par.j2(b) + 12 * mu * hdot * par.k3(b)) /
         (12 * mu * par.j3(b));
    int peak = 0;
    for (int k = 1; k <= kScan; ++k) {
      if (pressure(b * k / kScan, q0) > pressure(b * peak / kScan, q0)) peak = k;
    }
    for (int k = peak + 1; k <= kScan; ++k) {
      if (pressure(b * k / kScan, q0) <= 0) {
        sc = bisect([&](double s) { return pressure(s, q0); }, b * (k - 1) / kScan, b * k / kScan);
        break;
      }
    }
  } else {
    auto g = [&](double s) { return pressure(s, 0.5 * u * par.h(s) + hdot * s); };
    sc = -1;
    for (int k = kScan / 2 + 1; k <= kScan && sc < 0; ++k) {  // downstream of the crown
      if (g(b * k / kScan) <= 0) sc = bisect(g, b * (k - 1) / kScan, b * k / kScan);
    }
    EXPECT_GT(sc, 0) << "the reference film does not rupture on the face";
    q0 = 0.5 * u * par.h(sc) + hdot * sc;
  }
  double sr = b;
  if (bc == PressureBoundary::kHalfSommerfeld && sc < b && p_trail > 0) {
    for (int k = kScan - 1; k >= 0; --k) {
      if (pressure(b * k / kScan, q0) <= 0) {
        sr = bisect([&](double s) { return pressure(s, q0); }, b * k / kScan, b * (k + 1) / kScan);
        break;
      }
    }
  }
  const double q_c = q0 - hdot * sc;
  const double q_out = q_c - hdot * (b - sr);
  auto full = [&](double s) {
    const double hs = par.h(s);
    return mu * u / hs + 0.5 * hs * 12 * mu * (0.5 * u * hs - (q0 - hdot * s)) / (hs * hs * hs);
  };
  auto partial = [&](double s) {
    const double hs = par.h(s);
    return mu * u / hs * std::min(1.0, 2 * q_c / (u * hs));
  };
  const double eps = 1e-10 * mu * u * b / par.h0;
  const double friction = integrate(full, 0, sc, eps) +
                          (sc < sr ? integrate(partial, sc, sr, eps) : 0) +
                          (sr < b ? integrate(full, sr, b, eps) : 0);
  return {q_out / u, sc, friction};
}

enum class Sweep { kFilm, kLeadingPressure, kSqueeze };

struct OutletCase {
  const char* name;
  PressureBoundary bc;
  double p_lead_Pa, p_trail_Pa, squeeze_m_per_s;
  Sweep sweep;  ///< h_min over 0.5 … 3 µm; else h_min 1 µm and ḣ over ±2 mm/s, or h_min 2.5 µm
                ///< and p_lead over 0 … 2 MPa
  int min_crossings;  ///< nodes the rupture must pass along the sweep
};

// The outlet flux is evaluated at the rupture located between nodes: along a fine sweep the
// rupture crosses many cells, and film_left must follow the closed form smoothly. (With the
// rupture taken at a node, half-Sommerfeld film_left jumped by up to 45 % between
// neighbouring films whatever the node count, friction by up to 9 %.)
TEST(RingSection, FilmLeftFollowsTheRuptureContinuously) {
  const double b = 1.5e-3, delta = 5e-6, u = 5.0, mu = 0.01;
  using PB = PressureBoundary;
  const std::vector<OutletCase> cases{
      // symmetric: the half-Sommerfeld zero sits on the crown node whatever h is
      {"HS, h_min sweep, no edge pressure", PB::kHalfSommerfeld, 0, 0, 0, Sweep::kFilm, 0},
      {"HS, h_min sweep, gas 0.5/0.1 MPa", PB::kHalfSommerfeld, 5e5, 1e5, 0, Sweep::kFilm, 2},
      {"HS, p_lead sweep, trailing 0.1 MPa", PB::kHalfSommerfeld, 0, 1e5, 0,
       Sweep::kLeadingPressure, 4},
      {"HS, squeeze sweep", PB::kHalfSommerfeld, 0, 0, 0, Sweep::kSqueeze, 10},
      {"HS, squeeze sweep, gas 0.3 MPa", PB::kHalfSommerfeld, 3e5, 0, 0, Sweep::kSqueeze, 10},
      // the film reforms ahead of the trailing edge's gas: JFO flux through the ruptured zone
      {"HS, squeeze sweep, trailing 0.2 MPa", PB::kHalfSommerfeld, 0, 2e5, 0, Sweep::kSqueeze, 10},
      {"Reynolds, h_min sweep", PB::kReynolds, 0, 0, 0, Sweep::kFilm, 5},
      {"Reynolds, p_lead sweep, approach squeeze", PB::kReynolds, 0, 0, -1e-3,
       Sweep::kLeadingPressure, 3},
      {"Reynolds, squeeze sweep, gas 0.5 MPa", PB::kReynolds, 5e5, 0, 0, Sweep::kSqueeze, 5},
  };
  std::printf(
      "  case: max |film_left/ref − 1|, max |Δ² of it|, max |friction/ref − 1|, "
      "max |Δ² of it|, nodes the rupture crosses\n");
  constexpr int kSweep = 241;
  for (const OutletCase& c : cases) {
    RingSectionSolver solver;
    std::vector<double> e_film(kSweep), e_fric(kSweep);
    double max_film = 0, max_fric = 0;
    int crossings = 0, cell = -1;
    for (int k = 0; k < kSweep; ++k) {
      const double t = k / (kSweep - 1.0);
      double h = 1e-6, p_lead = c.p_lead_Pa, squeeze = c.squeeze_m_per_s;
      if (c.sweep == Sweep::kFilm) h = 0.5e-6 * std::pow(6.0, t);
      if (c.sweep == Sweep::kLeadingPressure) {
        h = 2.5e-6;  // the gas pressure of the order of the film's
        p_lead = 2e6 * t;
      }
      if (c.sweep == Sweep::kSqueeze) squeeze = -2e-3 + 4e-3 * t;
      SectionInputs in = smooth_inputs(b, delta, u, c.bc, 101);
      in.pressure_top_Pa = p_lead;  // upstroke: the top edge leads
      in.pressure_bottom_Pa = c.p_trail_Pa;
      in.squeeze_rate_m_per_s = squeeze;
      SectionResult r;
      ASSERT_EQ(solver.solve_film(in, h, r), SectionStatus::kConverged) << c.name << " " << k;
      const ParabolaOutlet ref =
          reference_outlet(Parabola{b, h, delta}, u, mu, squeeze, p_lead, c.p_trail_Pa, c.bc);
      e_film[k] = r.film_left_m / ref.film_left_m - 1;
      e_fric[k] = r.friction_viscous_N_per_m / ref.friction_N_per_m - 1;
      max_film = std::max(max_film, std::abs(e_film[k]));
      max_fric = std::max(max_fric, std::abs(e_fric[k]));
      const int c_k = static_cast<int>(
          std::upper_bound(r.x_m.begin(), r.x_m.begin() + r.n, ref.rupture_m) - r.x_m.begin());
      if (k > 0) crossings += std::abs(c_k - cell);
      cell = c_k;
    }
    double d2_film = 0, d2_fric = 0;
    for (int k = 1; k + 1 < kSweep; ++k) {
      d2_film = std::max(d2_film, std::abs(e_film[k + 1] - 2 * e_film[k] + e_film[k - 1]));
      d2_fric = std::max(d2_fric, std::abs(e_fric[k + 1] - 2 * e_fric[k] + e_fric[k - 1]));
    }
    std::printf("  %-42s %.2e %.2e  %.2e %.2e  %d\n", c.name, max_film, d2_film, max_fric, d2_fric,
                crossings);
    EXPECT_GE(crossings, c.min_crossings) << c.name;
    // Against the closed form: the 101-node film within 0.1 % (second order in the cell),
    // its friction within 1 % (first order: the nodal quadrature across the rupture).
    EXPECT_LE(max_film, 1e-3) << c.name;
    EXPECT_LE(max_fric, 1e-2) << c.name;
    // Smooth along the sweep: the error's second difference stays far below a jump's.
    EXPECT_LE(d2_film, 1e-4) << c.name;
    EXPECT_LE(d2_fric, 5e-4) << c.name;
  }
}

TEST(RingSection, StarvedLoadSolveIsReproducedByTheFilmSolve) {
  for (PressureBoundary bc : {PressureBoundary::kHalfSommerfeld, PressureBoundary::kReynolds}) {
    for (double supply : {0.15e-6, 0.3e-6, 0.6e-6}) {
      for (double load : {300.0, 800.0, 2000.0}) {
        SectionInputs in = rough_inputs(bc);
        in.squeeze = SqueezeMode::kExplicit;
        in.applied_load_N_per_m = load;
        in.supplied_film_m = supply;
        RingSectionSolver solver;
        SectionResult r, f;
        const SectionStatus st = solver.solve_load(in, r);
        if (st != SectionStatus::kConverged) continue;
        ASSERT_EQ(solver.solve_film(in, r.h_min_m, f), SectionStatus::kConverged);
        EXPECT_CLOSE(f.load_hydro_N_per_m + f.load_asperity_N_per_m, load,
                     ringguard::test::rel(1e-5))
            << "bc " << int(bc) << " supply " << supply << " load " << load;
        EXPECT_CLOSE(f.x1_over_b, r.x1_over_b, Tolerance(1e-6, 0))
            << "bc " << int(bc) << " supply " << supply << " load " << load;
      }
    }
  }
}

TEST(RingSection, StarvedStiffnessIsTheTotalDerivative) {
  SectionInputs in = rough_inputs(PressureBoundary::kHalfSommerfeld);
  in.squeeze = SqueezeMode::kExplicit;
  in.supplied_film_m = 0.1e-6;
  RingSectionSolver solver;
  for (double h : {0.5e-6, 0.7e-6}) {
    SectionResult r, rp, rm;
    ASSERT_EQ(solver.solve_film(in, h, r), SectionStatus::kConverged);
    ASSERT_TRUE(r.starved) << h << " film left " << r.film_left_m;
    const double dh = 1e-5 * h;
    ASSERT_EQ(solver.solve_film(in, h + dh, rp), SectionStatus::kConverged);
    ASSERT_EQ(solver.solve_film(in, h - dh, rm), SectionStatus::kConverged);
    const double fd = -((rp.load_hydro_N_per_m + rp.load_asperity_N_per_m) -
                        (rm.load_hydro_N_per_m + rm.load_asperity_N_per_m)) /
                      (2 * dh);
    EXPECT_CLOSE(r.stiffness_N_per_m2, fd, ringguard::test::rel(2e-3)) << h;
  }
}

TEST(RingSection, HeavyLoadBelowSigmaIsCarriedByAsperitiesAlone) {
  SectionInputs in;
  in.profile = FaceProfile::barrel(1.5e-3, 6e-6);
  in.ring_velocity_m_per_s = 0.0;
  in.viscosity_Pa_s = 0.01;
  in.contact = {0.3e-6, 0.04, 1e-3, composite_modulus_Pa(210e9, 0.3, 345e9, 0.27)};
  in.applied_load_N_per_m = 2000.0;
  RingSectionSolver solver;
  SectionResult r;
  ASSERT_EQ(solver.solve_load(in, r), SectionStatus::kConverged);
  EXPECT_LT(r.h_min_m, 0.3e-6);
  EXPECT_EQ(r.regime, Regime::kFullBoundary);
  EXPECT_EQ(r.load_hydro_N_per_m, 0.0);
  EXPECT_LE(std::abs(r.residual_rel), 1e-6);
  EXPECT_CLOSE(r.h_min_m, solver.critical_film_m(in), ringguard::test::rel(1e-9));
}

TEST(RingSection, MinimumAtTheTrailingEdgeStaysFinite) {
  // A wedge whose minimum sits at the trailing edge: the attachment search must not run onto
  // the edge and divide by a zero cell (found by a random-input review).
  SectionInputs in;
  in.profile = FaceProfile::barrel(2.637e-3, 1.319e-7, 5.58e-4, -1.028e-3);
  in.ring_velocity_m_per_s = -2.33;
  in.viscosity_Pa_s = 0.01;
  in.contact = {5.89e-7, 0.04, 1e-3, 1e11};
  in.applied_load_N_per_m = 754.8;
  in.supplied_film_m = 8.62e-8;
  in.squeeze = SqueezeMode::kImplicit;
  in.previous_h_min_m = 1.67e-6;
  in.time_step_s = 2.235e-5;
  in.boundary = PressureBoundary::kReynolds;
  in.nodes = 338;
  RingSectionSolver solver;
  SectionResult r;
  const SectionStatus st = solver.solve_load(in, r);
  EXPECT_NE(st, SectionStatus::kInvalidInput);
  EXPECT_TRUE(std::isfinite(r.h_min_m));
  EXPECT_TRUE(std::isfinite(r.load_hydro_N_per_m));
  FilmEvaluation e;
  ASSERT_TRUE(solver.evaluate(in, 1e-6, 2.637e-3 * (1 - 1e-14), e));
  EXPECT_TRUE(std::isfinite(e.load_hydro_N_per_m));
  EXPECT_TRUE(std::isfinite(e.inlet_flux_m2_per_s));
}

TEST(RingSection, AsperityLoadOfATiltedWedgeConvergesWithNodes) {
  for (double tilt : {0.01, 0.05}) {
    SectionInputs in;
    in.profile = FaceProfile::barrel(1.5e-3, 0.0, 0.0, tilt);
    in.contact = {0.3e-6, 0.04, 1e-3, 1e11};
    in.viscosity_Pa_s = 0.01;
    RingSectionSolver solver;
    FilmEvaluation e101, e401;
    in.nodes = 101;
    ASSERT_TRUE(solver.evaluate(in, 0.3e-6, 0.0, e101));
    in.nodes = 401;
    ASSERT_TRUE(solver.evaluate(in, 0.3e-6, 0.0, e401));
    // Independent: F_a = K σ/|g'| ∫₀^∞ F_{5/2}(λ_min + t) dt for a straight wedge from its
    // minimum at the edge.
    const double k = asperity_pressure_coefficient_Pa(in.contact);
    const double slope = std::tan(tilt);
    auto f = [&](double t) { return gt_f52_exact(1.0 + t); };
    const double ref = k * 0.3e-6 / slope * integrate(f, 0.0, 12.0, 1e-14);
    EXPECT_CLOSE(e101.load_asperity_N_per_m, ref, ringguard::test::rel(1e-2)) << tilt;
    EXPECT_CLOSE(e401.load_asperity_N_per_m, ref, ringguard::test::rel(1e-3)) << tilt;
  }
}

TEST(RingSection, TableProfileOfABarrelGivesTheBarrelsResult) {
  const double b = 1.5e-3, d = 6e-6;
  double drop[41];
  for (int i = 0; i < 41; ++i) {
    const double u = 2.0 * (i / 40.0 - 0.5);
    drop[i] = d * u * u;
  }
  SectionInputs barrel = rough_inputs(PressureBoundary::kHalfSommerfeld);
  barrel.profile = FaceProfile::barrel(b, d);
  SectionInputs table = barrel;
  table.profile = FaceProfile::table(b, drop, 41);
  RingSectionSolver solver;
  SectionResult rb, rt;
  ASSERT_EQ(solver.solve_film(barrel, 0.8e-6, rb), SectionStatus::kConverged);
  ASSERT_EQ(solver.solve_film(table, 0.8e-6, rt), SectionStatus::kConverged);
  EXPECT_CLOSE(rt.load_hydro_N_per_m, rb.load_hydro_N_per_m, ringguard::test::rel(1e-9));
  EXPECT_CLOSE(rt.load_asperity_N_per_m, rb.load_asperity_N_per_m, ringguard::test::rel(1e-9));
}

TEST(RingSection, DownstrokeMirrorsTheUpstroke) {
  SectionInputs up = rough_inputs(PressureBoundary::kReynolds);
  up.squeeze = SqueezeMode::kExplicit;
  up.profile = FaceProfile::barrel(1.5e-3, 8e-6, 0.1e-3, 2e-4);
  up.applied_load_N_per_m = 700.0;
  up.supplied_film_m = 0.4e-6;
  SectionInputs down = up;
  down.ring_velocity_m_per_s = -up.ring_velocity_m_per_s;
  down.profile = FaceProfile::barrel(1.5e-3, 8e-6, -0.1e-3, -2e-4);  // the face turned over
  std::swap(down.pressure_top_Pa, down.pressure_bottom_Pa);
  RingSectionSolver solver;
  SectionResult ru, rd;
  ASSERT_EQ(solver.solve_load(up, ru), SectionStatus::kConverged);
  ASSERT_EQ(solver.solve_load(down, rd), SectionStatus::kConverged);
  EXPECT_CLOSE(rd.h_min_m, ru.h_min_m, ringguard::test::rel(1e-9));
  EXPECT_CLOSE(rd.x1_over_b, ru.x1_over_b, Tolerance(1e-9, 0));
  EXPECT_CLOSE(rd.friction_N_per_m, ru.friction_N_per_m, ringguard::test::rel(1e-9));
  for (int i = 0; i < ru.n; ++i) {
    EXPECT_CLOSE(rd.pressure_Pa[ru.n - 1 - i], ru.pressure_Pa[i], Tolerance(1e-6, 1e-9));
  }
}

TEST(RingSection, SmallestLargestAndEvenNodeCounts) {
  for (int n : {5, 6, 100, 401}) {
    SectionInputs in = rough_inputs(PressureBoundary::kHalfSommerfeld);
    in.nodes = n;
    in.applied_load_N_per_m = 500.0;
    RingSectionSolver solver;
    SectionResult r;
    EXPECT_EQ(solver.solve_load(in, r), SectionStatus::kConverged) << n;
    EXPECT_EQ(r.n, n);
    EXPECT_LE(std::abs(r.residual_rel), 1e-6) << n;
  }
}

// Upstroke with a separating ring (implicit squeeze), supply h̄ ≈ 3.24 µm close to h_min/2:
// from a cycle solve whose Newton could not converge on this section. The flooded inlet
// flux exceeds U h̄ from h ≈ 5.437 µm; there the inlet flux q(x₁) falls with x₁ to a minimum
// (near x₁ ≈ 0.3 b) and rises again before the minimum clearance, so the attachment point
// is the first zero of q(x₁) − U h̄ well upstream of the minimum.
SectionInputs separating_squeeze_inputs() {
  SectionInputs in;
  in.profile = FaceProfile::barrel(1.2e-3, 6e-6, 0.0, 0.0);
  in.ring_velocity_m_per_s = -6.4018559204231194;
  in.viscosity_Pa_s = 0.022853069742715178;
  in.pressure_top_Pa = 76206.609838515054;
  in.pressure_bottom_Pa = 15241.321967703012;
  in.applied_load_N_per_m = 311.22815158643783;
  in.supplied_film_m = 3.2414964428877458e-06;
  in.squeeze = SqueezeMode::kImplicit;
  in.previous_h_min_m = 5.4306053555291086e-06;
  in.time_step_s = 0.00022222222222222223;
  in.nodes = 41;
  in.contact = {2e-7, 0.04, 1e-3, 142438379918.25275};
  in.boundary_friction_coefficient = 0.1;
  return in;
}

TEST(RingSection, FloodedToStarvedIsContinuousUnderSeparatingSqueeze) {
  const SectionInputs in = separating_squeeze_inputs();
  const double q_bar = std::abs(in.ring_velocity_m_per_s) * in.supplied_film_m;
  RingSectionSolver solver;
  SectionResult prev, r;
  const double h_a = 5.40e-6, h_b = 5.50e-6;
  const int steps = 1000;
  const double dh = (h_b - h_a) / steps;
  bool seen_flooded = false, seen_starved = false;
  for (int k = 0; k <= steps; ++k) {
    const double h = h_a + dh * k;
    ASSERT_EQ(solver.solve_film(in, h, r), SectionStatus::kConverged) << h;
    const double f = r.load_hydro_N_per_m + r.load_asperity_N_per_m;
    ASSERT_GT(r.load_hydro_N_per_m, 0.0) << "film detached at h = " << h;
    ASSERT_LT(r.x1_over_b, 0.2) << h;
    if (r.starved) {
      seen_starved = true;
      // The attachment point is where the attached film carries exactly the supply.
      EXPECT_CLOSE(r.inlet_flux_m2_per_s, q_bar, ringguard::test::rel(1e-9)) << h;
    } else {
      EXPECT_EQ(r.x1_over_b, 0.0);
      EXPECT_LE(r.inlet_flux_m2_per_s, q_bar * (1 + 1e-12)) << h;
      seen_flooded = true;
    }
    if (k > 0) {
      const double f_prev = prev.load_hydro_N_per_m + prev.load_asperity_N_per_m;
      // F is continuous and decreasing: a step changes it by no more than the local
      // stiffness allows (the threshold is a kink, so the larger of the two sides).
      const double stiff = std::max(prev.stiffness_N_per_m2, r.stiffness_N_per_m2);
      EXPECT_LT(f, f_prev) << h;
      EXPECT_LE(f_prev - f, 1.5 * stiff * dh) << h;
      // x₁ leaves 0 continuously: dx₁/dh here is below 0.2 b per 0.1 µm.
      EXPECT_LE(std::abs(r.x1_over_b - prev.x1_over_b), 2e6 * dh) << h;
    }
    prev = r;
  }
  EXPECT_TRUE(seen_flooded);
  EXPECT_TRUE(seen_starved);
}

TEST(RingSection, SeparatingSqueezeLoadSolveConvergesAndMatchesTheFilmSolve) {
  const SectionInputs in = separating_squeeze_inputs();
  const double f_r = in.applied_load_N_per_m;
  for (bool warm : {false, true}) {
    SectionInputs w = in;
    w.warm_start = warm;
    RingSectionSolver solver;
    SectionResult r;
    ASSERT_EQ(solver.solve_load(w, r), SectionStatus::kConverged) << warm;
    EXPECT_LE(std::abs(r.residual_rel), 1e-6);
    EXPECT_TRUE(r.starved);
    EXPECT_GT(r.x1_over_b, 0.0);
    EXPECT_CLOSE(r.inlet_flux_m2_per_s, std::abs(in.ring_velocity_m_per_s) * in.supplied_film_m,
                 ringguard::test::rel(1e-8));
    // The prescribed-film evaluation a coupled (cycle) Newton uses gives the same state …
    SectionResult f;
    ASSERT_EQ(solver.solve_film(w, r.h_min_m, f), SectionStatus::kConverged);
    EXPECT_CLOSE(f.load_hydro_N_per_m + f.load_asperity_N_per_m, f_r, ringguard::test::rel(1e-5));
    EXPECT_CLOSE(f.x1_over_b, r.x1_over_b, Tolerance(1e-6, 0));
  }
  // … so Newton on the film solve's F(h) with its stiffness and a backtracking line search
  // on |F − F_R|, started on the flooded side as a cycle solver would, converges. (Across
  // the old jump no h had |F − F_R| below ~40 N/m.) The threshold itself is a kink — x₁ =
  // max(0, …), the stiffness rises ~13× — so undamped Newton may cycle around it; damping
  // is what a coupled solver needs there.
  RingSectionSolver solver;
  SectionResult f;
  auto residual = [&](double h) {
    EXPECT_EQ(solver.solve_film(in, h, f), SectionStatus::kConverged);
    return f.load_hydro_N_per_m + f.load_asperity_N_per_m - f_r;
  };
  double h = 5.40e-6;
  double res = residual(h);
  bool converged = false;
  for (int it = 0; it < 30 && !converged; ++it) {
    if (std::abs(res) <= 1e-8 * f_r) {
      converged = true;
      break;
    }
    ASSERT_GT(f.stiffness_N_per_m2, 0.0);
    const double step = res / f.stiffness_N_per_m2;
    bool accepted = false;
    for (double alpha = 1.0; alpha > 1e-6 && !accepted; alpha *= 0.5) {
      const double rt = residual(h + alpha * step);
      if (std::abs(rt) < (1.0 - 1e-4 * alpha) * std::abs(res)) {
        h += alpha * step;
        res = rt;
        accepted = true;
      }
    }
    ASSERT_TRUE(accepted) << "line search stalled at h = " << h << ", residual " << res;
    (void)residual(h);  // the accepted point's state (stiffness) for the next step
  }
  EXPECT_TRUE(converged) << "last h " << h << ", residual " << res;
  EXPECT_TRUE(f.starved);
  EXPECT_GT(f.x1_over_b, 0.0);
}

TEST(RingSection, SolveAllocatesNothing) {
  gt_tables_init();
  SectionInputs in = rough_inputs(PressureBoundary::kReynolds);
  in.applied_load_N_per_m = 500.0;
  in.squeeze = SqueezeMode::kExplicit;
  in.supplied_film_m = 0.4e-6;
  RingSectionSolver solver;
  SectionResult r;
  SectionStatus st = SectionStatus::kInvalidInput;
  EXPECT_NO_ALLOCATION(st = solver.solve_load(in, r));
  EXPECT_EQ(st, SectionStatus::kConverged);
}

}  // namespace

// Approach squeeze on a thin supply (a top ring running into TDC on 0.43 µm of oil): the
// load jumps from the flooded film's to none at the flooded→starved threshold. The load
// solve must report that limit where it is — attached and carrying more than F_R just
// thinner, detached just thicker — with the attached film's capacity.
TEST(RingSection, DetachmentLimitSitsAtTheJumpWithItsCapacity) {
  SectionInputs in;
  in.profile = FaceProfile::barrel(1.2e-3, 6e-6);
  in.contact = {2e-7, 0.04, 1e-3, composite_modulus_Pa(210e9, 0.3, 345e9, 0.27)};
  in.boundary_friction_coefficient = 0.1;
  in.nodes = 41;
  in.ring_velocity_m_per_s = -2.447818353129914;
  in.viscosity_Pa_s = 0.01879811302932588;
  in.applied_load_N_per_m = 219.7802197802198;
  in.supplied_film_m = 4.2528585414354674e-07;
  in.squeeze = SqueezeMode::kImplicit;
  in.previous_h_min_m = 1.4955805140850101e-06;
  in.time_step_s = 0.00022222222222222223;
  RingSectionSolver solver;
  SectionResult r, below, above;
  ASSERT_EQ(solver.solve_load(in, r), SectionStatus::kDetachmentLimit);
  EXPECT_CLOSE(r.load_hydro_N_per_m + r.load_asperity_N_per_m, in.applied_load_N_per_m,
               ringguard::test::rel(1e-6));
  ASSERT_EQ(solver.solve_film(in, r.h_min_m * (1.0 - 1e-7), below), SectionStatus::kConverged);
  ASSERT_EQ(solver.solve_film(in, r.h_min_m * (1.0 + 1e-7), above), SectionStatus::kConverged);
  EXPECT_GT(below.load_hydro_N_per_m + below.load_asperity_N_per_m, 2.0 * in.applied_load_N_per_m);
  EXPECT_LT(above.load_hydro_N_per_m + above.load_asperity_N_per_m, 1e-3 * in.applied_load_N_per_m);
  EXPECT_CLOSE(r.detachment_capacity_N_per_m,
               below.load_hydro_N_per_m + below.load_asperity_N_per_m, ringguard::test::rel(1e-3));
  EXPECT_LT(r.iterations, 120);  // the threshold search, not ~30 starved bisections
}
