// Lubricant viscosity and vapour pressure against independent references: the published
// PHYSICS.md figures (ν40 ≈ 67 cSt, ν100 ≈ 9.6 cSt), the laws written out by hand here,
// central finite differences for every analytic derivative, the geometry of the ASTM D341
// chart and of the Clausius–Clapeyron plot (straight lines), and literature boiling points.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "no_alloc.hpp"
#include "ringguard/models/lubricant.hpp"
#include "tolerance.hpp"

namespace {

using ringguard::models::Antoine;
using ringguard::models::antoine_constants;
using ringguard::models::fit_walther;
using ringguard::models::kinematic_viscosity_m2_per_s;
using ringguard::models::Lubricant;
using ringguard::models::OilSpecies;
using ringguard::models::vapour_pressure;
using ringguard::models::viscosity;
using ringguard::models::ViscosityLaw;
using ringguard::test::Tolerance;

constexpr double kC0 = 273.15;  // 0 °C in K
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Lubricant walther_oil() {
  Lubricant oil;
  oil.law = ViscosityLaw::kWalther;
  return oil;
}

double cSt(const Lubricant& oil, double temp_K) {
  return kinematic_viscosity_m2_per_s(oil, temp_K) * 1e6;
}

// The Vogel law of PHYSICS.md, typed in from the page.
double vogel_by_hand_cSt(double temp_degC) {
  return 0.076642 * std::exp(1009.863 / (temp_degC + 109.047));
}

// ---------------------------------------------------------------- viscosity

TEST(Viscosity, VogelDefaultGivesThePublishedGradeFigures) {
  const Lubricant oil;
  const double nu40 = cSt(oil, 40.0 + kC0);
  const double nu100 = cSt(oil, 100.0 + kC0);
  EXPECT_CLOSE(nu40, vogel_by_hand_cSt(40.0), Tolerance(0, 1e-14));
  EXPECT_CLOSE(nu100, vogel_by_hand_cSt(100.0), Tolerance(0, 1e-14));
  // PHYSICS.md: "ν40 ≈ 67 cSt, ν100 ≈ 9.6 cSt" — to the digits given. Measured 67.145 and
  // 9.6040 cSt; both inside SAE J300's xW-30 band for ν100 (9.3–12.5 cSt).
  EXPECT_NEAR(nu40, 67.0, 0.5);
  EXPECT_NEAR(nu100, 9.6, 0.05);
  EXPECT_GE(nu100, 9.3);
  EXPECT_LT(nu100, 12.5);
}

TEST(Viscosity, DynamicIsDensityTimesKinematic) {
  for (const double rho : {850.0, 912.5}) {
    for (const ViscosityLaw law : {ViscosityLaw::kVogel, ViscosityLaw::kWalther}) {
      Lubricant oil;
      oil.law = law;
      oil.density_kg_per_m3 = rho;
      for (double t = 250.0; t <= 480.0; t += 23.0) {
        EXPECT_CLOSE(viscosity(oil, t).dynamic_Pa_s, rho * kinematic_viscosity_m2_per_s(oil, t),
                     Tolerance(0, 1e-15))
            << t;
      }
    }
  }
  // μ40 of the default oil: 850 kg/m³ × 67.145 mm²/s = 0.05707 Pa·s.
  EXPECT_CLOSE(viscosity(Lubricant{}, 40.0 + kC0).dynamic_Pa_s,
               850.0 * vogel_by_hand_cSt(40.0) * 1e-6, Tolerance(0, 1e-14));
}

TEST(Viscosity, AnalyticDerivativeMatchesCentralDifferenceBothLaws) {
  // Step: ν changes by a factor ~e over ~20 K at the cold end, so h = 1e-3 K gives an
  // O(h²) truncation error ~1e-9 relative and a rounding error ~1e-13/h ≈ 1e-10.
  const double h = 1e-3;
  for (const Lubricant& oil : {Lubricant{}, walther_oil()}) {
    for (double t = oil.valid_min_K; t <= oil.valid_max_K + 1e-9; t += 11.0) {
      const double fd =
          (viscosity(oil, t + h).dynamic_Pa_s - viscosity(oil, t - h).dynamic_Pa_s) / (2.0 * h);
      const auto v = viscosity(oil, t);
      EXPECT_CLOSE(v.d_dT_Pa_s_per_K, fd, Tolerance(0, 1e-7)) << static_cast<int>(oil.law) << t;
      EXPECT_LT(v.d_dT_Pa_s_per_K, 0.0);
    }
  }
}

TEST(Viscosity, WaltherDefaultIsTheTwoPointFitOfTheVogelLaw) {
  const double t40 = 40.0 + kC0;
  const double t100 = 100.0 + kC0;
  const Lubricant vogel;
  const Lubricant walther = walther_oil();

  double a = 0.0;
  double b = 0.0;
  ASSERT_TRUE(fit_walther(t40, kinematic_viscosity_m2_per_s(vogel, t40), t100,
                          kinematic_viscosity_m2_per_s(vogel, t100), a, b));
  // The header's defaults are the fit rounded to 11 significant digits.
  EXPECT_CLOSE(walther.walther_A, a, Tolerance(0, 1e-10));
  EXPECT_CLOSE(walther.walther_B, b, Tolerance(0, 1e-10));

  // Through both grade points (the rounding of A, B shows as < 1e-9 in ν).
  EXPECT_CLOSE(cSt(walther, t40), vogel_by_hand_cSt(40.0), Tolerance(0, 1e-8));
  EXPECT_CLOSE(cSt(walther, t100), vogel_by_hand_cSt(100.0), Tolerance(0, 1e-8));

  // Between them the two forms differ: measured Walther 21.409 cSt vs Vogel 21.576 cSt at
  // 70 °C, −0.78 %. Require agreement to 1.5 % (a few %, and tight enough to catch a
  // mis-fitted default).
  const double w70 = cSt(walther, 70.0 + kC0);
  const double v70 = vogel_by_hand_cSt(70.0);
  EXPECT_CLOSE(w70, v70, Tolerance(0, 0.015));
  EXPECT_CLOSE(w70 / v70 - 1.0, -0.0078, Tolerance(5e-4, 0));
}

TEST(Viscosity, WaltherMatchesAstmD341ByHand) {
  const Lubricant oil = walther_oil();
  for (const double t : {253.15, 300.0, 343.15, 400.0, 473.15}) {
    // D341: log10 log10 (ν + 0.7) = A − B log10 T  ⇒  ν = 10^(10^(A − B log10 T)) − 0.7.
    const double by_hand =
        std::pow(10.0, std::pow(10.0, oil.walther_A - oil.walther_B * std::log10(t))) - 0.7;
    EXPECT_CLOSE(cSt(oil, t), by_hand, Tolerance(0, 1e-12)) << t;
  }
  // The defining chart property: log log (ν + 0.7) against log T is a straight line — any
  // three points are collinear, with slope −B.
  const double x[3] = {std::log10(260.0), std::log10(330.0), std::log10(450.0)};
  double w[3];
  for (int i = 0; i < 3; ++i) {
    w[i] = std::log10(std::log10(cSt(oil, std::pow(10.0, x[i])) + 0.7));
  }
  EXPECT_CLOSE((w[1] - w[0]) / (x[1] - x[0]), -oil.walther_B, Tolerance(0, 1e-9));
  EXPECT_CLOSE((w[2] - w[1]) / (x[2] - x[1]), -oil.walther_B, Tolerance(0, 1e-9));
}

TEST(Viscosity, FitWaltherRefusesBadInput) {
  const double nu1 = 67e-6;
  const double nu2 = 9.6e-6;
  double a = 1.5;
  double b = 2.5;
  EXPECT_FALSE(fit_walther(313.15, nu1, 313.15, nu2, a, b));  // same temperature
  EXPECT_FALSE(fit_walther(-1.0, nu1, 373.15, nu2, a, b));
  EXPECT_FALSE(fit_walther(0.0, nu1, 373.15, nu2, a, b));
  EXPECT_FALSE(fit_walther(313.15, 0.3e-6, 373.15, nu2, a, b));  // log10(1.0) = 0
  EXPECT_FALSE(fit_walther(313.15, -1e-6, 373.15, nu2, a, b));
  EXPECT_FALSE(fit_walther(313.15, nu2, 373.15, nu1, a, b));  // thickens when hot: B < 0
  EXPECT_FALSE(fit_walther(313.15, kNaN, 373.15, nu2, a, b));
  EXPECT_FALSE(fit_walther(kInf, nu1, 373.15, nu2, a, b));
  EXPECT_EQ(a, 1.5);  // untouched on failure
  EXPECT_EQ(b, 2.5);
  // Order of the points does not matter.
  double a1 = 0, b1 = 0, a2 = 0, b2 = 0;
  ASSERT_TRUE(fit_walther(313.15, nu1, 373.15, nu2, a1, b1));
  ASSERT_TRUE(fit_walther(373.15, nu2, 313.15, nu1, a2, b2));
  EXPECT_CLOSE(a1, a2, Tolerance(0, 1e-13));
  EXPECT_CLOSE(b1, b2, Tolerance(0, 1e-13));
}

TEST(Viscosity, RangeFlagAndUndefinedDomain) {
  for (const Lubricant& oil : {Lubricant{}, walther_oil()}) {
    EXPECT_TRUE(viscosity(oil, oil.valid_min_K).in_range);
    EXPECT_TRUE(viscosity(oil, oil.valid_max_K).in_range);
    EXPECT_TRUE(viscosity(oil, 350.0).in_range);
    const auto cold = viscosity(oil, oil.valid_min_K - 1.0);
    const auto hot = viscosity(oil, oil.valid_max_K + 1.0);
    EXPECT_FALSE(cold.in_range);
    EXPECT_FALSE(hot.in_range);
    // Outside: still the law's smooth value (a finite, positive number), only flagged.
    EXPECT_GT(cold.dynamic_Pa_s, viscosity(oil, oil.valid_min_K).dynamic_Pa_s);
    EXPECT_LT(hot.dynamic_Pa_s, viscosity(oil, oil.valid_max_K).dynamic_Pa_s);
    EXPECT_GT(hot.dynamic_Pa_s, 0.0);
    for (const double t : {kNaN, kInf, -kInf}) {
      const auto v = viscosity(oil, t);
      EXPECT_TRUE(std::isnan(v.dynamic_Pa_s)) << t;
      EXPECT_TRUE(std::isnan(v.d_dT_Pa_s_per_K)) << t;
      EXPECT_FALSE(v.in_range) << t;
      EXPECT_TRUE(std::isnan(kinematic_viscosity_m2_per_s(oil, t))) << t;
    }
  }
  // Vogel has a pole at T[°C] = −c = −109.047 °C (164.1 K); beyond it, NaN.
  const Lubricant vogel;
  EXPECT_TRUE(std::isnan(viscosity(vogel, kC0 - 120.0).dynamic_Pa_s));
  EXPECT_TRUE(std::isnan(viscosity(vogel, 100.0).dynamic_Pa_s));
  EXPECT_FALSE(viscosity(vogel, 100.0).in_range);
  EXPECT_TRUE(std::isfinite(viscosity(vogel, 200.0).dynamic_Pa_s));  // far out, but defined
  // Walther is defined for every T > 0 K.
  EXPECT_TRUE(std::isnan(viscosity(walther_oil(), 0.0).dynamic_Pa_s));
  EXPECT_TRUE(std::isnan(viscosity(walther_oil(), -5.0).dynamic_Pa_s));
}

TEST(Viscosity, IsValid) {
  EXPECT_TRUE(is_valid(Lubricant{}));
  EXPECT_TRUE(is_valid(walther_oil()));
  auto bad = [](auto mutate) {
    Lubricant oil;
    mutate(oil);
    return is_valid(oil);
  };
  EXPECT_FALSE(bad([](Lubricant& o) { o.density_kg_per_m3 = 0.0; }));
  EXPECT_FALSE(bad([](Lubricant& o) { o.density_kg_per_m3 = kNaN; }));
  EXPECT_FALSE(bad([](Lubricant& o) { o.valid_max_K = o.valid_min_K; }));
  EXPECT_FALSE(bad([](Lubricant& o) { o.valid_min_K = -1.0; }));
  EXPECT_FALSE(bad([](Lubricant& o) { o.vogel_a_cSt = -0.07; }));
  EXPECT_FALSE(bad([](Lubricant& o) { o.vogel_b_degC = -10.0; }));
  EXPECT_FALSE(bad([](Lubricant& o) { o.valid_min_K = 150.0; }));  // below the Vogel pole
  EXPECT_FALSE(bad([](Lubricant& o) { o.walther_A = kInf; }));     // checked for either law
  EXPECT_FALSE(bad([](Lubricant& o) {
    o.law = ViscosityLaw::kWalther;
    o.walther_B = 0.0;
  }));
  EXPECT_TRUE(bad([](Lubricant& o) {
    o.law = ViscosityLaw::kWalther;
    o.valid_min_K = 150.0;  // no pole in the Walther form
  }));
}

// ---------------------------------------------------------------- vapour pressure

double antoine_by_hand_Pa(double A, double B, double C, double t_K) {
  return std::exp(A - B / (t_K + C));
}

TEST(VapourPressure, ConstantsAreThePinnedOnes) {
  const Antoine sq = antoine_constants(OilSpecies::kSqualane);
  EXPECT_EQ(sq.a, 23.415931871);
  EXPECT_EQ(sq.b_K, 6843.8124909);
  EXPECT_EQ(sq.c_K, -112.446);
  EXPECT_EQ(sq.valid_min_K, 363.0);
  EXPECT_EQ(sq.valid_max_K, 513.0);
  const Antoine tr = antoine_constants(OilSpecies::kTriacontane);
  EXPECT_EQ(tr.a, 21.847387879);
  EXPECT_EQ(tr.b_K, 5681.6287170);
  EXPECT_EQ(tr.c_K, -171.85);
  EXPECT_EQ(tr.valid_min_K, 462.0);
  EXPECT_EQ(tr.valid_max_K, 722.0);
  // C₃₀H₆₂ from IUPAC conventional atomic weights: 30 × 12.011 + 62 × 1.008 = 422.826 g/mol.
  for (const Antoine& a : {sq, tr}) {
    EXPECT_CLOSE(a.molar_mass_kg_per_mol, (30 * 12.011 + 62 * 1.008) * 1e-3, Tolerance(1e-5, 0));
    EXPECT_TRUE(is_valid(a));
  }
  Antoine bad = sq;
  bad.c_K = -400.0;  // pole inside the range
  EXPECT_FALSE(is_valid(bad));
  bad = sq;
  bad.valid_max_K = 300.0;
  EXPECT_FALSE(is_valid(bad));
  bad = sq;
  bad.molar_mass_kg_per_mol = kNaN;
  EXPECT_FALSE(is_valid(bad));
}

TEST(VapourPressure, AntoineByHand) {
  // Squalane at 400 K: ln p = 23.415931871 − 6843.8124909/287.554 = −0.38416, p = 0.6810 Pa.
  const auto sq = vapour_pressure(antoine_constants(OilSpecies::kSqualane), 400.0);
  EXPECT_CLOSE(sq.pressure_Pa, antoine_by_hand_Pa(23.415931871, 6843.8124909, -112.446, 400.0),
               Tolerance(0, 1e-14));
  EXPECT_CLOSE(sq.pressure_Pa, 0.68102, Tolerance(0, 1e-4));
  EXPECT_TRUE(sq.in_range);
  EXPECT_FALSE(sq.extrapolated);
  // n-triacontane at 600 K.
  const auto tr = vapour_pressure(antoine_constants(OilSpecies::kTriacontane), 600.0);
  EXPECT_CLOSE(tr.pressure_Pa, antoine_by_hand_Pa(21.847387879, 5681.6287170, -171.85, 600.0),
               Tolerance(0, 1e-14));
}

TEST(VapourPressure, DerivativeMatchesCentralDifferenceInsideAndOutside) {
  for (const OilSpecies s : {OilSpecies::kSqualane, OilSpecies::kTriacontane}) {
    const Antoine a = antoine_constants(s);
    for (double t = 290.0; t <= 900.0; t += 13.0) {
      // Keep the stencil on one side of a range end (the second derivative jumps there).
      if (std::abs(t - a.valid_min_K) < 0.1 || std::abs(t - a.valid_max_K) < 0.1) continue;
      const double h = 1e-3 * t / 400.0;
      const double fd =
          (vapour_pressure(a, t + h).pressure_Pa - vapour_pressure(a, t - h).pressure_Pa) /
          (2.0 * h);
      const auto v = vapour_pressure(a, t);
      EXPECT_CLOSE(v.d_dT_Pa_per_K, fd, Tolerance(0, 1e-7)) << static_cast<int>(s) << " " << t;
      EXPECT_GT(v.d_dT_Pa_per_K, 0.0);
    }
  }
}

TEST(VapourPressure, ContinuousInValueAndSlopeAtBothRangeEnds) {
  for (const OilSpecies s : {OilSpecies::kSqualane, OilSpecies::kTriacontane}) {
    const Antoine a = antoine_constants(s);
    for (const double end : {a.valid_min_K, a.valid_max_K}) {
      const double eps = 1e-7;
      const auto in = vapour_pressure(a, end == a.valid_min_K ? end + eps : end - eps);
      const auto out = vapour_pressure(a, end == a.valid_min_K ? end - eps : end + eps);
      const auto at = vapour_pressure(a, end);
      EXPECT_TRUE(in.in_range);
      EXPECT_TRUE(at.in_range);  // ends belong to the range
      EXPECT_FALSE(out.in_range);
      EXPECT_TRUE(out.extrapolated);
      // Over 2·eps the value moves by d ln p/dT · 2e-7 ≈ 1e-8 relative; the slope by less.
      EXPECT_CLOSE(out.pressure_Pa, in.pressure_Pa, Tolerance(0, 1e-7)) << end;
      EXPECT_CLOSE(out.d_dT_Pa_per_K, in.d_dT_Pa_per_K, Tolerance(0, 1e-7)) << end;
      // The extrapolation evaluated right at the end (limit from outside) is Antoine's value.
      EXPECT_CLOSE(out.pressure_Pa, at.pressure_Pa, Tolerance(0, 1e-7)) << end;
    }
  }
}

TEST(VapourPressure, ExtrapolationIsClausiusClapeyron) {
  const Antoine a = antoine_constants(OilSpecies::kSqualane);
  // ln p linear in 1/T outside, with slope −B·T_e²/(T_e + C)² taken at the nearest end.
  const auto check_line = [&](const double(&t)[3], double end) {
    double x[3];
    double y[3];
    for (int i = 0; i < 3; ++i) {
      const auto v = vapour_pressure(a, t[i]);
      EXPECT_FALSE(v.in_range);
      EXPECT_TRUE(v.extrapolated);
      x[i] = 1.0 / t[i];
      y[i] = std::log(v.pressure_Pa);
    }
    const double slope = -a.b_K * end * end / ((end + a.c_K) * (end + a.c_K));
    EXPECT_CLOSE((y[1] - y[0]) / (x[1] - x[0]), slope, Tolerance(0, 1e-9));
    EXPECT_CLOSE((y[2] - y[1]) / (x[2] - x[1]), slope, Tolerance(0, 1e-9));
    // And the line passes through Antoine's point at the end.
    const double y_end = a.a - a.b_K / (end + a.c_K);
    EXPECT_CLOSE(y[0] + slope * (1.0 / end - x[0]), y_end, Tolerance(1e-10, 0));
  };
  check_line({280.0, 310.0, 350.0}, a.valid_min_K);
  check_line({530.0, 600.0, 700.0}, a.valid_max_K);
  // Antoine itself is *not* straight in (1/T, ln p) (C ≠ 0): inside, the chord slopes differ.
  const double y1 = std::log(vapour_pressure(a, 370.0).pressure_Pa);
  const double y2 = std::log(vapour_pressure(a, 440.0).pressure_Pa);
  const double y3 = std::log(vapour_pressure(a, 510.0).pressure_Pa);
  const double s12 = (y2 - y1) / (1 / 440.0 - 1 / 370.0);
  const double s23 = (y3 - y2) / (1 / 510.0 - 1 / 440.0);
  EXPECT_GT(std::abs(s12 / s23 - 1.0), 0.05);
}

TEST(VapourPressure, AgreesWithLiteratureNormalBoilingPoints) {
  // n-triacontane: normal boiling point 449.7 °C = 722.85 K (CRC Handbook), just past the
  // 722 K end of its Antoine range. Measured p(722 K) = 100.7 kPa against 101.325 kPa; the
  // fit ends at the boiling point, so agreement within 5 % (≈ 0.3 K in T) is a fair test.
  const auto tr = vapour_pressure(antoine_constants(OilSpecies::kTriacontane), 722.0);
  EXPECT_TRUE(tr.in_range);
  EXPECT_CLOSE(tr.pressure_Pa, 101325.0, Tolerance(0, 0.05));
  // Squalane: literature normal boiling point ≈ 693 K (≈ 420 °C), 180 K above the fitted
  // range — a constant enthalpy of vaporisation over 180 K is crude, so this only checks
  // that the Clausius–Clapeyron extrapolation is not absurd. Measured p(693 K) = 165 kPa (1.63 ×
  // 1 atm), i.e. an extrapolated boiling point of 673 K, 20 K low: within a factor of 2.
  const auto sq = vapour_pressure(antoine_constants(OilSpecies::kSqualane), 693.0);
  EXPECT_TRUE(sq.extrapolated);
  EXPECT_GT(sq.pressure_Pa, 101325.0 / 2.0);
  EXPECT_LT(sq.pressure_Pa, 101325.0 * 2.0);
}

TEST(VapourPressure, NonPhysicalTemperatureGivesNaNAndNoFlags) {
  const Antoine a = antoine_constants(OilSpecies::kSqualane);
  for (const double t : {0.0, -10.0, kNaN, kInf, -kInf}) {
    const auto v = vapour_pressure(a, t);
    EXPECT_TRUE(std::isnan(v.pressure_Pa)) << t;
    EXPECT_TRUE(std::isnan(v.d_dT_Pa_per_K)) << t;
    EXPECT_FALSE(v.in_range) << t;
    EXPECT_FALSE(v.extrapolated) << t;
  }
  // Very cold: tiny but positive and finite (no underflow to a negative or NaN).
  const auto cold = vapour_pressure(a, 200.0);
  EXPECT_GT(cold.pressure_Pa, 0.0);
  EXPECT_TRUE(std::isfinite(cold.pressure_Pa));
}

// ---------------------------------------------------------------- RT contract

TEST(Lubricant, HotFunctionsDoNotAllocate) {
  const Lubricant vogel;
  const Lubricant walther = walther_oil();
  const Antoine sq = antoine_constants(OilSpecies::kSqualane);
  volatile double sink = 0.0;
  EXPECT_NO_ALLOCATION(sink = viscosity(vogel, 350.0).dynamic_Pa_s);
  EXPECT_NO_ALLOCATION(sink = viscosity(walther, 350.0).d_dT_Pa_s_per_K);
  EXPECT_NO_ALLOCATION(sink = kinematic_viscosity_m2_per_s(vogel, 500.0));
  EXPECT_NO_ALLOCATION(sink = vapour_pressure(sq, 450.0).pressure_Pa);
  EXPECT_NO_ALLOCATION(sink = vapour_pressure(sq, 600.0).d_dT_Pa_per_K);
  EXPECT_NO_ALLOCATION(sink = antoine_constants(OilSpecies::kTriacontane).a);
  EXPECT_NO_ALLOCATION(sink = is_valid(vogel) ? 1.0 : 0.0);
  double a = 0.0;
  double b = 0.0;
  EXPECT_NO_ALLOCATION(sink = fit_walther(313.15, 67e-6, 373.15, 9.6e-6, a, b) ? 1.0 : 0.0);
  (void)sink;
}

}  // namespace
