// Archard wear, eq. (1), against hand computations with the PHYSICS.md defaults, its
// defining proportionalities, and a second formulation (the depth rate integrated across a
// ring face must give the per-length volume rate).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "no_alloc.hpp"
#include "ringguard/models/wear.hpp"
#include "tolerance.hpp"

namespace {

using ringguard::models::archard_depth_rate_m_per_s;
using ringguard::models::archard_volume_rate_m2_per_s;
using ringguard::models::kGreyIronLiner;
using ringguard::models::kNitridedSteelRing;
using ringguard::models::kSapphireBore;
using ringguard::models::WearMaterial;
using ringguard::test::Tolerance;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Archard, DefaultsAreThePublishedOnes) {
  EXPECT_EQ(kGreyIronLiner.wear_coefficient, 2.5e-10);
  EXPECT_EQ(kGreyIronLiner.hardness_Pa, 250e6);
  EXPECT_EQ(kNitridedSteelRing.wear_coefficient, 1.25e-10);
  EXPECT_EQ(kNitridedSteelRing.hardness_Pa, 1200e6);
  // Knoop 2000 kgf/mm², 1 kgf/mm² = 9.80665 N / 1e-6 m².
  EXPECT_CLOSE(kSapphireBore.hardness_Pa, 19.6133e9, Tolerance(0, 1e-12));
  for (const WearMaterial& m : {kGreyIronLiner, kNitridedSteelRing, kSapphireBore}) {
    EXPECT_TRUE(is_valid(m));
  }
}

TEST(Archard, HandComputationWithTheDefaults) {
  // A top ring carrying 2 kN/m on asperities (e.g. 2 MPa over a 1 mm contact band) at
  // 7 m/s, about the peak piston speed of the optical engine (90 mm stroke) at 1500 rpm.
  const double w = 2000.0;  // N/m
  const double v = 7.0;     // m/s
  // Liner: 2.5e-10 × 2000 × 7 / 250e6 = 1.4e-14 m²/s.
  EXPECT_CLOSE(archard_volume_rate_m2_per_s(kGreyIronLiner, w, v), 1.4e-14, Tolerance(0, 1e-14));
  // Ring: 1.25e-10 × 2000 × 7 / 1.2e9 = 1.4583e-15 m²/s.
  EXPECT_CLOSE(archard_volume_rate_m2_per_s(kNitridedSteelRing, w, v), 1.75e-12 / 1.2e3,
               Tolerance(0, 1e-14));
  // Sapphire: 2.5e-10 × 2000 × 7 / 19.6133e9 = 1.7845e-16 m²/s.
  EXPECT_CLOSE(archard_volume_rate_m2_per_s(kSapphireBore, w, v), 3.5e-6 / 19.6133e9,
               Tolerance(0, 1e-14));
  // Depth rate at 2 MPa, 7 m/s on the liner: 2.5e-10 × 2e6 × 7 / 250e6 = 1.4e-11 m/s
  // (≈ 50 nm per hour of continuous contact).
  EXPECT_CLOSE(archard_depth_rate_m_per_s(kGreyIronLiner, 2e6, v), 1.4e-11, Tolerance(0, 1e-14));
}

TEST(Archard, ProportionalInLoadAndSpeedSignIgnored) {
  for (const WearMaterial& m : {kGreyIronLiner, kNitridedSteelRing, kSapphireBore}) {
    const double base = archard_volume_rate_m2_per_s(m, 1234.5, 6.7);
    EXPECT_CLOSE(archard_volume_rate_m2_per_s(m, 2 * 1234.5, 6.7), 2 * base, Tolerance(0, 1e-15));
    EXPECT_CLOSE(archard_volume_rate_m2_per_s(m, 1234.5, 3 * 6.7), 3 * base, Tolerance(0, 1e-15));
    EXPECT_EQ(archard_volume_rate_m2_per_s(m, 1234.5, -6.7), base);  // down- and upstroke
    const double depth = archard_depth_rate_m_per_s(m, 3e6, 4.0);
    EXPECT_CLOSE(archard_depth_rate_m_per_s(m, 6e6, 4.0), 2 * depth, Tolerance(0, 1e-15));
    EXPECT_EQ(archard_depth_rate_m_per_s(m, 3e6, -4.0), depth);
  }
  // Harder surface, same k → less wear, by the hardness ratio.
  EXPECT_CLOSE(archard_depth_rate_m_per_s(kSapphireBore, 1e6, 5.0) /
                   archard_depth_rate_m_per_s(kGreyIronLiner, 1e6, 5.0),
               250e6 / kSapphireBore.hardness_Pa, Tolerance(0, 1e-14));
}

TEST(Archard, ZeroLoadOrZeroSpeedWearsNothing) {
  for (const WearMaterial& m : {kGreyIronLiner, kNitridedSteelRing, kSapphireBore}) {
    EXPECT_EQ(archard_volume_rate_m2_per_s(m, 0.0, 10.0), 0.0);
    EXPECT_EQ(archard_volume_rate_m2_per_s(m, -0.0, 10.0), 0.0);  // −0.0 is zero, not negative
    EXPECT_EQ(archard_volume_rate_m2_per_s(m, 500.0, 0.0), 0.0);  // dead centres
    EXPECT_EQ(archard_depth_rate_m_per_s(m, 0.0, -3.0), 0.0);
  }
  // k = 0 is a valid (wear-free) material.
  EXPECT_EQ(archard_depth_rate_m_per_s(WearMaterial{0.0, 1e9}, 1e6, 3.0), 0.0);
}

TEST(Archard, DepthRateIntegratedAcrossTheFaceIsTheVolumeRate) {
  // Parabolic asperity pressure over a 1.2 mm band: p(x) = p0·(1 − (2x/b − 1)²); its line load
  // is w = (2/3)·p0·b in closed form. Midpoint quadrature of the depth rate must give the
  // volume rate of that w (linearity of eq. 1 in the load).
  const double b = 1.2e-3;
  const double p0 = 4e6;
  const double v = -5.5;
  const int n = 20000;
  double volume_rate = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = (i + 0.5) * b / n;
    const double s = 2.0 * x / b - 1.0;
    volume_rate += archard_depth_rate_m_per_s(kGreyIronLiner, p0 * (1.0 - s * s), v) * (b / n);
  }
  EXPECT_CLOSE(volume_rate, archard_volume_rate_m2_per_s(kGreyIronLiner, 2.0 / 3.0 * p0 * b, v),
               Tolerance(0, 1e-8));
}

TEST(Archard, InvalidInputGivesNaN) {
  const WearMaterial m = kGreyIronLiner;
  EXPECT_TRUE(std::isnan(archard_volume_rate_m2_per_s(m, -1.0, 5.0)));  // tensile "load"
  EXPECT_TRUE(std::isnan(archard_depth_rate_m_per_s(m, -1e-300, 5.0)));
  for (const double bad : {kNaN, kInf, -kInf}) {
    EXPECT_TRUE(std::isnan(archard_volume_rate_m2_per_s(m, bad, 5.0))) << bad;
    EXPECT_TRUE(std::isnan(archard_volume_rate_m2_per_s(m, 100.0, bad))) << bad;
    EXPECT_TRUE(std::isnan(archard_depth_rate_m_per_s(m, bad, 5.0))) << bad;
    EXPECT_TRUE(std::isnan(archard_depth_rate_m_per_s(m, 1e6, bad))) << bad;
  }
  for (const WearMaterial& bad_m :
       {WearMaterial{-1e-10, 250e6}, WearMaterial{2.5e-10, 0.0}, WearMaterial{2.5e-10, -250e6},
        WearMaterial{kNaN, 250e6}, WearMaterial{2.5e-10, kInf}}) {
    EXPECT_FALSE(is_valid(bad_m));
    EXPECT_TRUE(std::isnan(archard_volume_rate_m2_per_s(bad_m, 100.0, 5.0)));
    EXPECT_TRUE(std::isnan(archard_depth_rate_m_per_s(bad_m, 1e6, 5.0)));
  }
}

TEST(Archard, DoesNotAllocate) {
  volatile double sink = 0.0;
  EXPECT_NO_ALLOCATION(sink = archard_volume_rate_m2_per_s(kGreyIronLiner, 2000.0, -8.0));
  EXPECT_NO_ALLOCATION(sink = archard_depth_rate_m_per_s(kSapphireBore, 2e6, 8.0));
  EXPECT_NO_ALLOCATION(sink = archard_depth_rate_m_per_s(kNitridedSteelRing, -1.0, 8.0));
  (void)sink;
}

}  // namespace
