#include "tolerance.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace ringguard::test {

bool is_close(double actual, double expected, Tolerance tol) {
  if (std::isnan(actual) || std::isnan(expected)) return false;
  if (std::isinf(actual) || std::isinf(expected)) return actual == expected;
  return std::abs(actual - expected) <= std::max(tol.abs, tol.rel * std::abs(expected));
}

::testing::AssertionResult IsClose(const char* actual_expr, const char* expected_expr,
                                   const char* /*tol_expr*/, double actual, double expected,
                                   Tolerance tol) {
  if (is_close(actual, expected, tol)) return ::testing::AssertionSuccess();
  const double diff = std::abs(actual - expected);
  const double allowed = std::max(tol.abs, tol.rel * std::abs(expected));
  return ::testing::AssertionFailure()
         << actual_expr << " = " << ::testing::PrintToString(actual) << " is not close to "
         << expected_expr << " = " << ::testing::PrintToString(expected) << ": |diff| = " << diff
         << " > allowed " << allowed << " (abs " << tol.abs << ", rel " << tol.rel
         << "); relative error " << (expected != 0.0 ? diff / std::abs(expected) : diff);
}

::testing::AssertionResult AllClose(const char* actual_expr, const char* expected_expr,
                                    const char* tol_expr, std::span<const double> actual,
                                    std::span<const double> expected, Tolerance tol) {
  if (actual.size() != expected.size()) {
    return ::testing::AssertionFailure() << actual_expr << " has " << actual.size() << " elements, "
                                         << expected_expr << " has " << expected.size();
  }
  for (std::size_t i = 0; i < actual.size(); ++i) {
    if (!is_close(actual[i], expected[i], tol)) {
      return IsClose(actual_expr, expected_expr, tol_expr, actual[i], expected[i], tol)
             << " (first mismatch at index " << i << " of " << actual.size() << ")";
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace ringguard::test
