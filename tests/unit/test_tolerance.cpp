#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "tolerance.hpp"

namespace {
using ringguard::test::is_close;
using ringguard::test::Tolerance;

TEST(Tolerance, RelativeScalesWithExpected) {
  EXPECT_TRUE(is_close(1000.9, 1000.0, ringguard::test::rel(1e-3)));
  EXPECT_FALSE(is_close(1001.1, 1000.0, ringguard::test::rel(1e-3)));
}

TEST(Tolerance, AbsoluteIsTheFloorNearZero) {
  EXPECT_FALSE(is_close(1e-12, 0.0, ringguard::test::rel(0.5)));
  EXPECT_TRUE(is_close(1e-12, 0.0, Tolerance{1e-11, 0.5}));
  // The larger of the two allowances applies.
  EXPECT_TRUE(is_close(10.5, 10.0, Tolerance{0.6, 1e-6}));
  EXPECT_TRUE(is_close(10.5, 10.0, Tolerance{1e-6, 0.06}));
  EXPECT_FALSE(is_close(10.5, 10.0, Tolerance{0.4, 0.04}));
}

TEST(Tolerance, NanAndInfinity) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(is_close(nan, nan, Tolerance{1.0, 1.0}));
  EXPECT_FALSE(is_close(nan, 1.0, Tolerance{1e300, 1.0}));
  EXPECT_TRUE(is_close(inf, inf, Tolerance{}));
  EXPECT_FALSE(is_close(-inf, inf, Tolerance{1e300, 1.0}));
  EXPECT_FALSE(is_close(1e308, inf, Tolerance{1e300, 1.0}));
}

TEST(Tolerance, MacrosReportFailures) {
  EXPECT_NONFATAL_FAILURE(EXPECT_CLOSE(2.0, 1.0, ringguard::test::rel(0.1)), "not close");
  const std::vector<double> a{1.0, 2.0, 3.5};
  const std::vector<double> b{1.0, 2.0, 3.0};
  EXPECT_NONFATAL_FAILURE(EXPECT_ALL_CLOSE(a, b, ringguard::test::abs(0.1)), "index 2");
  const std::vector<double> c{1.0, 2.0};
  EXPECT_NONFATAL_FAILURE(EXPECT_ALL_CLOSE(a, c, ringguard::test::abs(0.1)), "elements");
  EXPECT_ALL_CLOSE(a, a, ringguard::test::abs(0.0));
}
}  // namespace
