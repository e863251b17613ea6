// Greenwood–Tripp contact (eqs. (11)–(13)) against independent references:
//  - a composite Simpson quadrature written here, in the variable w with s − λ = w³ (the
//    implementation uses a peak-following trapezoidal rule in u with s − λ = u², closed
//    forms and a continued fraction; nothing is shared), its own convergence checked by
//    halving the step;
//  - the Gaussian moment F_n(0) = 2^{n/2} Γ((n+1)/2)/(2√π) and PHYSICS.md's closed form of F_2;
//  - values of Γ(n+1) e^{−λ²/4} D_{−n−1}(λ)/√(2π) (parabolic-cylinder function) printed by
//    mpmath 1.2.1 at 30 digits (`mp.gamma(n+1)/mp.sqrt(2*mp.pi)*mp.exp(-l**2/4)*mp.pcfd(-n-1,l)`);
//  - hand arithmetic for E' and for the eq. (11) prefactor; finite differences for every
//    derivative.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>

#include "no_alloc.hpp"
#include "ringguard/models/greenwood_tripp.hpp"
#include "rng.hpp"
#include "tolerance.hpp"

namespace {

namespace gt = ringguard::models;
using ringguard::test::Tolerance;
constexpr double kPi = std::numbers::pi;

double phi(double x) { return std::exp(-0.5 * x * x) / std::sqrt(2.0 * kPi); }

// F_n(λ) by composite Simpson with N intervals in w, s − λ = t = w³:
//   F_n = (2π)^{-1/2} ∫_0^∞ 3 w^{3n+2} e^{−(w³+λ)²/2} dw.
// 3n + 2 ≥ 5, so the integrand has a bounded fourth derivative at w = 0 and Simpson converges
// at O(N⁻⁴). For λ ≥ 0 the factor e^{−λ²/2} is taken out (e^{−λt − t²/2} inside) so that
// small values keep their relative accuracy. The upper end drops terms below e^{−80}.
double simpson_f(double n, double lambda, int intervals) {
  const double t_max = lambda >= 0.0 ? -lambda + std::sqrt(lambda * lambda + 160.0) : 13.0 - lambda;
  const double w_max = std::cbrt(t_max);
  const double dw = w_max / intervals;
  auto f = [&](double w) {
    const double t = w * w * w;
    const double e =
        lambda >= 0.0 ? -(lambda * t + 0.5 * t * t) : -0.5 * (t + lambda) * (t + lambda);
    return 3.0 * std::pow(w, 3.0 * n + 2.0) * std::exp(e);
  };
  double sum = f(0.0) + f(w_max);
  for (int i = 1; i < intervals; ++i) sum += (i % 2 == 1 ? 4.0 : 2.0) * f(i * dw);
  const double integral = sum * dw / 3.0;
  return lambda >= 0.0 ? phi(lambda) * integral : integral / std::sqrt(2.0 * kPi);
}

// F_n(λ) for λ ≪ 0 by Simpson in s over [−13, 13] (the integrand (s − λ)^n is smooth there).
double simpson_f_very_negative(double n, double lambda) {
  const int intervals = 20000;
  const double a = -13.0;
  const double ds = 26.0 / intervals;
  auto f = [&](double s) { return std::pow(s - lambda, n) * phi(s); };
  double sum = f(a) + f(-a);
  for (int i = 1; i < intervals; ++i) sum += (i % 2 == 1 ? 4.0 : 2.0) * f(a + i * ds);
  return sum * ds / 3.0;
}

struct Order {
  double n;
  double (*exact)(double) noexcept;
  const char* name;
};
const std::array<Order, 4> kOrders{{{1.0, gt::gt_f1_exact, "F_1"},
                                    {1.5, gt::gt_f32_exact, "F_3/2"},
                                    {2.0, gt::gt_f2_exact, "F_2"},
                                    {2.5, gt::gt_f52_exact, "F_5/2"}}};

TEST(GreenwoodTripp, ExactMatchesIndependentSimpsonQuadrature) {
  constexpr int kIntervals = 40000;
  for (const Order& o : kOrders) {
    for (int i = 0; i <= 72; ++i) {
      const double lambda = -1.0 + 0.125 * i;
      const double fine = simpson_f(o.n, lambda, kIntervals);
      const double coarse = simpson_f(o.n, lambda, kIntervals / 2);
      // Simpson's truncation error at kIntervals is ≈ |fine − coarse|/15; the two agree to
      // ~3e-14 (rounding), so the reference is good to a few 1e-14.
      ASSERT_CLOSE(coarse, fine, Tolerance(0.0, 3e-13)) << o.name << " λ=" << lambda;
      EXPECT_CLOSE(o.exact(lambda), fine, Tolerance(0.0, 3e-13)) << o.name << " λ=" << lambda;
    }
  }
}

TEST(GreenwoodTripp, ExactMatchesGaussianMomentAtZero) {
  for (const Order& o : kOrders) {
    const double moment =
        std::pow(2.0, o.n / 2.0) * std::tgamma((o.n + 1.0) / 2.0) / (2.0 * std::sqrt(kPi));
    EXPECT_CLOSE(o.exact(0.0), moment, Tolerance(0.0, 1e-15)) << o.name;
  }
  EXPECT_CLOSE(gt::gt_f2_exact(0.0), 0.5, Tolerance(0.0, 1e-16));
  EXPECT_CLOSE(gt::gt_f1_exact(0.0), 1.0 / std::sqrt(2.0 * kPi), Tolerance(0.0, 1e-16));
}

TEST(GreenwoodTripp, ExactMatchesMpmathParabolicCylinderValues) {
  struct Row {
    double lambda;
    std::array<double, 4> f;  // F_1, F_3/2, F_2, F_5/2
  };
  const std::array<Row, 10> rows{{
      {-1.0, {1.0833154705876863, 1.4045974704739524, 1.9246602166562292, 2.7555018673794269}},
      {-0.25, {0.53634469822358014, 0.60508267998361654, 0.73279250023881876, 0.93788920415990929}},
      {0.5, {0.19779655740130603, 0.19520360374379063, 0.20963926002533388, 0.24040157067407211}},
      {1.0,
       {0.083315470587686298, 0.075668177390975071, 0.075339783343770753, 0.080562335570811469}},
      {1.5,
       {0.029306793762604629, 0.024639480307483736, 0.022847010624951123, 0.02286305602081809}},
      {2.0,
       {0.0084907026168296375, 0.0066481776235870931, 0.0057687267145199321,
        0.0054237051974844139}},
      {3.0,
       {0.0003821543170477236, 0.00026396755426946728, 0.00020343508048692374,
        0.00017087299621442437}},
      {4.0,
       {7.1452584324056668e-6, 4.4391559585392519e-6, 3.0902081034972542e-6,
        2.3533810525876061e-6}},
      {6.0,
       {1.5635697959709664e-10, 8.2035805898151654e-11, 4.8445767455118284e-11,
        3.1429685319198841e-11}},
      {8.0,
       {7.5502624119464989e-17, 3.4783997922186912e-17, 1.8075064471458499e-17,
        1.0339176028096327e-17}},
  }};
  for (const Row& r : rows) {
    for (std::size_t k = 0; k < kOrders.size(); ++k) {
      EXPECT_CLOSE(kOrders[k].exact(r.lambda), r.f[k], Tolerance(0.0, 2e-14))
          << kOrders[k].name << " λ=" << r.lambda;
    }
  }
}

TEST(GreenwoodTripp, IntegerOrdersMatchClosedForms) {
  // PHYSICS.md: F_2 = ½(1 + λ²) erfc(λ/√2) − λ e^{−λ²/2}/√(2π); F_1 = φ(λ) − λ Q(λ);
  // and the recurrence F_2 = F_0 − λ F_1 with F_0 = Q. Evaluated as written here the closed
  // forms cancel at large λ (F_2 loses ~λ⁴/2 × 1 ulp), hence the tolerance growing with λ⁴;
  // the Simpson and mpmath tests above hold the large-λ values to 3e-13 and 2e-14.
  for (int i = 0; i <= 180; ++i) {
    const double lambda = -3.0 + 0.0625 * i;
    const double q = 0.5 * std::erfc(lambda / std::sqrt(2.0));
    const double f2 =
        0.5 * (1.0 + lambda * lambda) * std::erfc(lambda / std::sqrt(2.0)) - lambda * phi(lambda);
    const double f1 = phi(lambda) - lambda * q;
    const double rel = std::max(2e-14, 1e-13 * lambda * lambda * lambda * lambda);
    EXPECT_CLOSE(gt::gt_f2_exact(lambda), f2, Tolerance(0.0, rel)) << lambda;
    EXPECT_CLOSE(gt::gt_f1_exact(lambda), f1, Tolerance(0.0, rel)) << lambda;
    if (lambda <= 2.0) {
      EXPECT_CLOSE(gt::gt_f2_exact(lambda), q - lambda * gt::gt_f1_exact(lambda),
                   Tolerance(0.0, 2e-14))
          << lambda;
    }
  }
}

TEST(GreenwoodTripp, ExactFarBelowZeroMatchesQuadrature) {
  // λ < −100 uses an expansion in 1/λ²; λ just above uses the quadrature.
  for (double lambda : {-99.5, -100.5, -150.0, -1000.0}) {
    for (const Order& o : kOrders) {
      EXPECT_CLOSE(o.exact(lambda), simpson_f_very_negative(o.n, lambda), Tolerance(0.0, 1e-13))
          << o.name << " λ=" << lambda;
    }
  }
  EXPECT_EQ(gt::gt_f52_exact(-INFINITY), INFINITY);
  EXPECT_EQ(gt::gt_f2_exact(-INFINITY), INFINITY);
  EXPECT_EQ(gt::gt_f52_exact(INFINITY), 0.0);
  EXPECT_EQ(gt::gt_f1_exact(INFINITY), 0.0);
  EXPECT_TRUE(std::isnan(gt::gt_f32_exact(NAN)));
  EXPECT_TRUE(std::isnan(gt::gt_f2_exact(NAN)));
}

// Derivative d/dλ F_n = −n F_{n−1}: the exact pairs against a 5-point finite difference.
TEST(GreenwoodTripp, ExactDerivativeIdentityHolds) {
  const double d = 1e-3;
  for (int i = 0; i <= 60; ++i) {
    const double lambda = -1.0 + 0.125 * i;
    auto fd = [&](double (*f)(double) noexcept) {
      return (f(lambda - 2 * d) - 8 * f(lambda - d) + 8 * f(lambda + d) - f(lambda + 2 * d)) /
             (12 * d);
    };
    EXPECT_CLOSE(fd(gt::gt_f2_exact), -2.0 * gt::gt_f1_exact(lambda), Tolerance(0.0, 1e-9))
        << lambda;
    EXPECT_CLOSE(fd(gt::gt_f52_exact), -2.5 * gt::gt_f32_exact(lambda), Tolerance(0.0, 1e-9))
        << lambda;
  }
}

struct Fast {
  double n;
  gt::GtValue (*fast)(double) noexcept;
  double (*exact)(double) noexcept;
  double (*exact_nm1)(double) noexcept;
  const char* name;
};
const std::array<Fast, 2> kFast{{{2.0, gt::gt_f2, gt::gt_f2_exact, gt::gt_f1_exact, "F_2"},
                                 {2.5, gt::gt_f52, gt::gt_f52_exact, gt::gt_f32_exact, "F_5/2"}}};

// Worst relative error of fast vs exact (value and derivative) over a set of λ.
struct Worst {
  double value_rel = 0.0, value_at = 0.0, deriv_rel = 0.0, deriv_at = 0.0;
  void add(const Fast& f, double lambda) {
    const gt::GtValue v = f.fast(lambda);
    const double e = f.exact(lambda);
    const double de = -f.n * f.exact_nm1(lambda);
    const double rv = std::abs(v.value - e) / e;
    const double rd = std::abs(v.d_dlambda - de) / std::abs(de);
    if (!(rv <= value_rel)) value_rel = rv, value_at = lambda;
    if (!(rd <= deriv_rel)) deriv_rel = rd, deriv_at = lambda;
  }
};

TEST(GreenwoodTripp, FastTableMatchesExactOnZeroToSix) {
  gt::gt_tables_init();
  auto rng = ringguard::test::test_rng();
  std::uniform_real_distribution<double> uni(0.0, gt::kGtTableMaxLambda);
  for (const Fast& f : kFast) {
    Worst w;
    for (int i = 0; i < 10000; ++i) w.add(f, gt::kGtTableMaxLambda * i / 9999.0);  // off-grid
    for (int i = 0; i <= 96; ++i) w.add(f, i / 16.0);                              // the nodes
    for (int i = 0; i < 2000; ++i) w.add(f, uni(rng));
    // Documented in greenwood_tripp.hpp: ≤ 2e-9 in value, ≤ 5e-8 in derivative (the brief
    // requires ≤ 1e-6).
    EXPECT_LE(w.value_rel, 2e-9) << f.name << " worst at λ=" << w.value_at;
    EXPECT_CLOSE(f.fast(w.value_at).value, f.exact(w.value_at), Tolerance(0.0, 2e-9)) << f.name;
    EXPECT_LE(w.deriv_rel, 5e-8) << f.name << " worst at λ=" << w.deriv_at;
  }
}

TEST(GreenwoodTripp, FastDerivativeMatchesFiniteDifferenceOfExact) {
  const double d = 1e-3;
  for (const Fast& f : kFast) {
    for (int i = 0; i <= 300; ++i) {
      const double lambda = 0.01 + 0.1 * i;  // [0.01, 30.01]: body and asymptotic tail
      const double fd = (f.exact(lambda - 2 * d) - 8 * f.exact(lambda - d) +
                         8 * f.exact(lambda + d) - f.exact(lambda + 2 * d)) /
                        (12 * d);
      // 5-point truncation error ≈ d⁴ F⁽⁵⁾/30 grows like λ⁴·1e-12·F'; 5e-8 covers both.
      EXPECT_CLOSE(f.fast(lambda).d_dlambda, fd, Tolerance(0.0, lambda < 6 ? 5e-8 : 2e-7))
          << f.name << " λ=" << lambda;
    }
  }
}

TEST(GreenwoodTripp, AsymptoticTailBeyondSixAsDocumented) {
  for (const Fast& f : kFast) {
    Worst w;
    for (int i = 1; i <= 5000; ++i) w.add(f, 6.0 + 31.0 * i / 5000.0);  // (6, 37]
    EXPECT_LE(w.value_rel, 1e-9) << f.name << " worst at λ=" << w.value_at;
    EXPECT_LE(w.deriv_rel, 1e-9) << f.name << " worst at λ=" << w.deriv_at;
    // The form's leading factor: F_n → φ(λ) Γ(n+1) λ^{−(n+1)} (1 − (n+1)(n+2)/(2λ²) + …).
    const double l = 30.0;
    const double lead = phi(l) * std::tgamma(f.n + 1.0) * std::pow(l, -(f.n + 1.0));
    // Terms (−1/2)^k Γ(n+2k+1)/(k! Γ(n+1) λ^{2k}), k ≤ 3; the next is ~2e-8 at λ = 30.
    const double y = 1.0 / (l * l);
    double a = 0.0;
    double term = 1.0;
    for (int k = 0; k <= 3; ++k) {
      a += term;
      term *= -0.5 * (f.n + 2 * k + 1) * (f.n + 2 * k + 2) * y / (k + 1);
    }
    EXPECT_CLOSE(f.fast(l).value, lead * a, Tolerance(0.0, 5e-8)) << f.name;
    // Continuity at λ_max = 6 (both tables interpolate the exact value and slope there).
    const double six = gt::kGtTableMaxLambda;
    const gt::GtValue below = f.fast(six);
    const gt::GtValue above = f.fast(std::nextafter(six, 7.0));
    EXPECT_CLOSE(above.value, below.value, Tolerance(0.0, 1e-13)) << f.name;
    EXPECT_CLOSE(above.d_dlambda, below.d_dlambda, Tolerance(0.0, 1e-13)) << f.name;
    // Beyond λ = 37 the true value is < 1e-300: exactly 0, also at +∞; NaN stays NaN.
    EXPECT_GT(f.fast(37.0).value, 0.0) << f.name;
    EXPECT_LT(f.exact(37.5), 1e-300) << f.name;
    for (double big : {37.5, 1e3, 1e300, static_cast<double>(INFINITY)}) {
      EXPECT_EQ(f.fast(big).value, 0.0) << f.name << " " << big;
      EXPECT_EQ(f.fast(big).d_dlambda, 0.0) << f.name << " " << big;
    }
    EXPECT_TRUE(std::isnan(f.fast(NAN).value)) << f.name;
    EXPECT_TRUE(std::isnan(f.fast(NAN).d_dlambda)) << f.name;
  }
}

TEST(GreenwoodTripp, FastBelowZeroIsExact) {
  for (const Fast& f : kFast) {
    for (double lambda : {-1e-12, -0.3, -1.0, -4.0, -50.0, -500.0}) {
      EXPECT_CLOSE(f.fast(lambda).value, f.exact(lambda), Tolerance(0.0, 1e-15)) << f.name;
      EXPECT_CLOSE(f.fast(lambda).d_dlambda, -f.n * f.exact_nm1(lambda), Tolerance(0.0, 1e-15))
          << f.name;
    }
    // Continuous (value and slope) across λ = 0 between the exact branch and the table.
    const gt::GtValue left = f.fast(-1e-300);
    const gt::GtValue right = f.fast(0.0);
    EXPECT_CLOSE(left.value, right.value, Tolerance(0.0, 1e-15)) << f.name;
    EXPECT_CLOSE(left.d_dlambda, right.d_dlambda, Tolerance(0.0, 1e-15)) << f.name;
  }
}

TEST(GreenwoodTripp, CompositeModulusConventionHasNoFactorTwo) {
  // Steel ring (210 GPa, ν = 0.3) on sapphire (345 GPa, ν = 0.27), by hand:
  // 0.91/210e9 = 4.33333e-12, 0.9271/345e9 = 2.68725e-12, sum 7.02058e-12 /Pa → 142.438 GPa.
  EXPECT_CLOSE(gt::composite_modulus_Pa(210e9, 0.3, 345e9, 0.27), 142438379918.25276,
               Tolerance(0.0, 1e-14));
  EXPECT_CLOSE(gt::composite_modulus_Pa(345e9, 0.27, 210e9, 0.3), 142.438e9, Tolerance(0.0, 3e-6));
  // Identical materials: E' = E/(2(1 − ν²)), not E/(1 − ν²) as in codes with the factor 2.
  EXPECT_CLOSE(gt::composite_modulus_Pa(210e9, 0.3, 210e9, 0.3), 210e9 / (2.0 * 0.91),
               Tolerance(0.0, 1e-15));
}

const gt::AsperityContact kRing{0.2e-6, 0.04, 1e-3, 142438379918.25276};

TEST(GreenwoodTripp, AsperityPressureMatchesHandComputation) {
  gt::gt_tables_init();
  // K = (16√2π/15)(σβη)² E' √(σ/β) = 4.739315 × 1.6e-3 × 1.424384e11 × 0.03162278
  //   = 3.4153924e7 Pa; at h = 0.3 µm (λ = 1.5), F_5/2 = 0.02286305602081809 (mpmath)
  //   so p_a = 7.808631e5 Pa.
  EXPECT_CLOSE(gt::asperity_pressure_coefficient_Pa(kRing), 34153923.567456172,
               Tolerance(0.0, 1e-14));
  EXPECT_CLOSE(gt::asperity_pressure_exact_Pa(kRing, 0.3e-6), 780863.0678534897,
               Tolerance(0.0, 1e-13));
  EXPECT_CLOSE(gt::asperity_pressure(kRing, 0.3e-6).pressure_Pa, 780863.0678534897,
               Tolerance(0.0, 2e-9));
  // dp_a/dh against central differences of the exact pressure.
  for (double h_m : {-0.1e-6, 0.0, 0.05e-6, 0.2e-6, 0.5e-6, 0.9e-6, 1.1e-6, 1.4e-6}) {
    const double dh = 1e-10;  // 5e-4 σ; 5-point stencil
    auto p_exact = [](double x) { return gt::asperity_pressure_exact_Pa(kRing, x); };
    const double fd = (p_exact(h_m - 2 * dh) - 8 * p_exact(h_m - dh) + 8 * p_exact(h_m + dh) -
                       p_exact(h_m + 2 * dh)) /
                      (12 * dh);
    const auto p = gt::asperity_pressure(kRing, h_m);
    EXPECT_CLOSE(p.d_dh_Pa_per_m, fd, Tolerance(0.0, 5e-8)) << h_m;
    EXPECT_LT(p.d_dh_Pa_per_m, 0.0) << h_m;
    EXPECT_CLOSE(p.pressure_Pa, gt::asperity_pressure_exact_Pa(kRing, h_m), Tolerance(0.0, 2e-9))
        << h_m;
  }
}

TEST(GreenwoodTripp, SmoothSurfacesCarryNoAsperityLoad) {
  gt::AsperityContact smooth = kRing;
  smooth.sigma_m = 0.0;
  ASSERT_TRUE(gt::is_valid(smooth));
  for (double h_m : {-1e-6, 0.0, 1e-9, 1e-6}) {
    EXPECT_EQ(gt::asperity_pressure(smooth, h_m).pressure_Pa, 0.0);
    EXPECT_EQ(gt::asperity_pressure(smooth, h_m).d_dh_Pa_per_m, 0.0);
    EXPECT_EQ(gt::asperity_pressure_exact_Pa(smooth, h_m), 0.0);
  }
}

TEST(GreenwoodTripp, ValidityCheck) {
  EXPECT_TRUE(gt::is_valid(kRing));
  auto with = [](auto mutate) {
    gt::AsperityContact c = kRing;
    mutate(c);
    return gt::is_valid(c);
  };
  EXPECT_FALSE(with([](gt::AsperityContact& c) { c.sigma_m = -1e-9; }));
  EXPECT_FALSE(with([](gt::AsperityContact& c) { c.sigma_m = NAN; }));
  EXPECT_FALSE(with([](gt::AsperityContact& c) { c.sigma_beta_eta = 0.0; }));
  EXPECT_FALSE(with([](gt::AsperityContact& c) { c.sigma_over_beta = -1e-3; }));
  EXPECT_FALSE(with([](gt::AsperityContact& c) { c.composite_modulus_Pa = 0.0; }));
  EXPECT_FALSE(with([](gt::AsperityContact& c) { c.composite_modulus_Pa = INFINITY; }));
}

// Why the common power-law fit 4.4086e-5 (4 − λ)^6.804 is not used (PHYSICS.md): about 10 %
// off for λ ≤ 2 and 74 % low at λ = 3, where the ring still carries asperity load.
TEST(GreenwoodTripp, LegacyPowerLawFitIsTooCoarse) {
  auto legacy = [](double lambda) { return 4.4086e-5 * std::pow(4.0 - lambda, 6.804); };
  for (double lambda = 0.0; lambda <= 2.0; lambda += 0.125) {
    EXPECT_LT(std::abs(legacy(lambda) / gt::gt_f52_exact(lambda) - 1.0), 0.11) << lambda;
  }
  EXPECT_NEAR(legacy(3.0) / gt::gt_f52_exact(3.0) - 1.0, -0.742, 0.002);
}

TEST(GreenwoodTripp, HotFunctionsDoNotAllocate) {
  gt::gt_tables_init();
  gt::gt_tables_init();  // idempotent
  double sink = 0.0;
  EXPECT_NO_ALLOCATION({
    for (int i = -100; i <= 1000; ++i) {
      const double lambda = 0.01 * i;
      sink += gt::gt_f2(lambda).value + gt::gt_f52(lambda).d_dlambda;
      sink += gt::asperity_pressure(kRing, lambda * kRing.sigma_m).pressure_Pa;
    }
  });
  EXPECT_NO_ALLOCATION({
    for (int i = -10; i <= 80; ++i) {
      const double lambda = 0.1 * i;
      sink += gt::gt_f1_exact(lambda) + gt::gt_f32_exact(lambda) + gt::gt_f2_exact(lambda) +
              gt::gt_f52_exact(lambda) + gt::asperity_pressure_exact_Pa(kRing, lambda * 1e-7);
    }
  });
  EXPECT_GT(sink, 0.0);
}

}  // namespace
