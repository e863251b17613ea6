// Seeded random numbers for tests: deterministic by default, reproducible on failure.
//
// test_rng() returns a std::mt19937_64 seeded from RINGGUARD_TEST_SEED when that variable
// is set (decimal), else from kDefaultTestSeed. The seed used is recorded as the gtest
// property "seed" so a failing run's seed appears in the XML report. No global RNG.
#pragma once

#include <cstdint>
#include <random>

namespace ringguard::test {

inline constexpr std::uint64_t kDefaultTestSeed = 20261213;

/// The seed test_rng() uses in this process.
[[nodiscard]] std::uint64_t test_seed();

/// A fresh generator seeded with test_seed() (the same sequence on every call).
[[nodiscard]] std::mt19937_64 test_rng();

}  // namespace ringguard::test
