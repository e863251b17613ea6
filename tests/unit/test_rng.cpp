#include <gtest/gtest.h>

#include "rng.hpp"

namespace {
TEST(TestRng, DeterministicForTheSameSeed) {
  auto a = ringguard::test::test_rng();
  auto b = ringguard::test::test_rng();
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a(), b());
}

TEST(TestRng, SeededFromTheDocumentedDefault) {
  if (std::getenv("RINGGUARD_TEST_SEED") != nullptr) GTEST_SKIP() << "seed overridden";
  EXPECT_EQ(ringguard::test::test_seed(), ringguard::test::kDefaultTestSeed);
  auto a = ringguard::test::test_rng();
  std::mt19937_64 reference(ringguard::test::kDefaultTestSeed);
  EXPECT_EQ(a(), reference());
}
}  // namespace
