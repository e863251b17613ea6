// Tolerance comparators for tests.
//
// Semantics (one rule everywhere): `actual` is close to `expected` under Tolerance{abs, rel}
// when   |actual − expected| ≤ max(abs, rel · |expected|).
// So abs is the floor that matters near zero and rel the fraction of the expected value
// elsewhere. NaN is never close to anything (not even NaN); ±inf is close only to the same
// infinity. The failure message gives both values, the difference, the allowed difference
// and the relative error.
#pragma once

#include <gtest/gtest.h>

#include <span>

namespace ringguard::test {

struct Tolerance {
  double abs{0.0};  ///< absolute floor, in the unit of the compared quantity
  double rel{0.0};  ///< fraction of |expected|
};

/// Relative tolerance only.
constexpr Tolerance rel(double r) { return Tolerance{0.0, r}; }
/// Absolute tolerance only.
constexpr Tolerance abs(double a) { return Tolerance{a, 0.0}; }

/// True when actual is close to expected by the rule above.
bool is_close(double actual, double expected, Tolerance tol);

::testing::AssertionResult IsClose(const char* actual_expr, const char* expected_expr,
                                   const char* tol_expr, double actual, double expected,
                                   Tolerance tol);

/// Element-wise; also fails on a size mismatch, naming the first bad index.
::testing::AssertionResult AllClose(const char* actual_expr, const char* expected_expr,
                                    const char* tol_expr, std::span<const double> actual,
                                    std::span<const double> expected, Tolerance tol);

}  // namespace ringguard::test

#define EXPECT_CLOSE(actual, expected, tol) \
  EXPECT_PRED_FORMAT3(::ringguard::test::IsClose, actual, expected, tol)
#define ASSERT_CLOSE(actual, expected, tol) \
  ASSERT_PRED_FORMAT3(::ringguard::test::IsClose, actual, expected, tol)
#define EXPECT_ALL_CLOSE(actual, expected, tol) \
  EXPECT_PRED_FORMAT3(::ringguard::test::AllClose, actual, expected, tol)
