#include "rng.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

namespace ringguard::test {

std::uint64_t test_seed() {
  if (const char* s = std::getenv("RINGGUARD_TEST_SEED"); s != nullptr && *s != '\0') {
    char* end = nullptr;
    const unsigned long long v = std::strtoull(s, &end, 10);
    if (end != nullptr && *end == '\0') return v;
  }
  return kDefaultTestSeed;
}

std::mt19937_64 test_rng() {
  const std::uint64_t seed = test_seed();
  if (::testing::UnitTest::GetInstance()->current_test_info() != nullptr) {
    ::testing::Test::RecordProperty("seed", std::to_string(seed));
  }
  return std::mt19937_64(seed);
}

}  // namespace ringguard::test
