#include <gtest/gtest.h>

#include <cmath>

#include "ringguard/models/ring_face.hpp"
#include "tolerance.hpp"

namespace {
using ringguard::models::FaceProfile;
using ringguard::test::Tolerance;

TEST(FaceProfile, BarrelIsTheParabolaOfPhysicsMd) {
  const double b = 1.5e-3, d = 6e-6, off = 0.1e-3;
  const auto p = FaceProfile::barrel(b, d, off);
  ASSERT_TRUE(p.valid());
  for (double x = 0; x <= b; x += b / 37) {
    const double u = 2 * (x - (0.5 * b + off)) / b;
    EXPECT_CLOSE(p.drop_m(x), d * u * u, Tolerance(1e-18, 1e-12));
  }
  EXPECT_CLOSE(p.min_position_m(), 0.5 * b + off, Tolerance(1e-15, 0));
}

TEST(FaceProfile, TiltMovesTheMinimumAndKeepsItZero) {
  const double b = 1.5e-3, d = 6e-6, tilt = 2e-3;
  const auto p = FaceProfile::barrel(b, d, 0.0, tilt);
  ASSERT_TRUE(p.valid());
  // Minimum of d(2(x−b/2)/b)² + x tan α, by calculus: x = b/2 − tan α b²/(8d).
  const double xm = 0.5 * b - std::tan(tilt) * b * b / (8 * d);
  EXPECT_CLOSE(p.min_position_m(), xm, Tolerance(1e-15, 0));
  EXPECT_NEAR(p.drop_m(xm), 0.0, 1e-18);
  EXPECT_GT(p.drop_m(0.0), 0.0);
  // Slope vs finite difference.
  for (double x = 0.1e-3; x < b; x += 0.2e-3) {
    const double fd = (p.drop_m(x + 1e-9) - p.drop_m(x - 1e-9)) / 2e-9;
    EXPECT_CLOSE(p.slope(x), fd, Tolerance(1e-8, 1e-6));
  }
}

TEST(FaceProfile, TableReproducesASampledBarrel) {
  const double b = 1.5e-3, d = 6e-6;
  double drop[33];
  for (int i = 0; i < 33; ++i) {
    const double u = 2.0 * (i / 32.0 - 0.5);
    drop[i] = d * u * u;
  }
  const auto t = FaceProfile::table(b, drop, 33);
  ASSERT_TRUE(t.valid());
  EXPECT_CLOSE(t.crown_height_m(), d, Tolerance(0, 1e-12));
  for (double x = 0; x <= b; x += b / 101) {
    const double u = 2 * (x - 0.5 * b) / b;
    EXPECT_NEAR(t.drop_m(x), d * u * u, 1e-15);  // exact for a parabola
  }
  EXPECT_FALSE(FaceProfile::table(b, drop, 1).valid());
  EXPECT_FALSE(FaceProfile::barrel(-1.0, d).valid());
  EXPECT_FALSE(FaceProfile::barrel(b, d, 0.8e-3).valid());
}
}  // namespace
