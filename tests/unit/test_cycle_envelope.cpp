// rt/cycle_envelope.hpp against a brute-force oracle: the worst value among the samples of
// the last 720° of crank travel (kept in a list here), which the binned envelope must match
// to within its one-bin (10°) resolution — i.e. lie between the oracle over the last 720° and
// the oracle over the last 730°.
#include "ringguard/rt/cycle_envelope.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numbers>
#include <random>
#include <utility>

#include "no_alloc.hpp"
#include "rng.hpp"

namespace rt = ringguard::rt;

namespace {

struct Oracle {
  std::deque<std::pair<double, double>> s;  // (unwrapped crank travel, value)
  void add(double travel, double v) { s.emplace_back(travel, v); }
  double worst(double now, double window, bool min) const {
    double w =
        min ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
    for (const auto& [a, v] : s) {
      if (now - a < window) w = min ? std::min(w, v) : std::max(w, v);
    }
    return w;
  }
};

void run(rt::Worst worst, double deg_per_step, std::uint64_t seed) {
  rt::CycleEnvelope env(worst);
  Oracle o;
  std::mt19937_64 rng = ringguard::test::test_rng();
  rng.discard(seed);
  std::uniform_real_distribution<double> noise(-1.0, 1.0);
  const bool min = worst == rt::Worst::kMin;
  double travel = 0.0;
  // The first cycle after the reset is passed through (warm-up: at most kBins bin entries,
  // one per step at most); the oracle's window starts after it.
  const double warm_up =
      std::max(720.0, static_cast<double>(rt::CycleEnvelope::kBins) * deg_per_step) +
      2.0 * deg_per_step;
  for (int k = 0; k < 20000; ++k) {
    // A stroke-periodic quantity (one bad stroke in four) plus noise.
    const double theta = std::fmod(travel + 30.0, 720.0);
    const double v = std::sin(theta * std::numbers::pi / 360.0) + 0.3 * noise(rng);
    if (travel >= warm_up) o.add(travel, v);
    const double e = env.update(theta, v);
    if (travel < warm_up) {
      // Passed through, not held — certainly before kBins − 2 bins were entered.
      if (travel <
          (rt::CycleEnvelope::kBins - 2) * std::max(deg_per_step, rt::CycleEnvelope::kBinDeg)) {
        ASSERT_EQ(e, v) << "warm-up step " << k;
      }
      travel += deg_per_step;
      continue;
    }
    if (travel < warm_up + 720.0 + rt::CycleEnvelope::kBinDeg) {  // the window filling
      travel += deg_per_step;
      continue;
    }
    const double strict = o.worst(travel, 720.0 - rt::CycleEnvelope::kBinDeg, min);
    const double loose = o.worst(travel, 720.0 + rt::CycleEnvelope::kBinDeg, min);
    if (min) {
      ASSERT_LE(e, strict) << "step " << k;
      ASSERT_GE(e, loose) << "step " << k;
    } else {
      ASSERT_GE(e, strict) << "step " << k;
      ASSERT_LE(e, loose) << "step " << k;
    }
    travel += deg_per_step;
  }
}

}  // namespace

TEST(CycleEnvelope, MinMatchesTheLastCycleAt10kHzAnd1500rpm) { run(rt::Worst::kMin, 0.9, 1); }
TEST(CycleEnvelope, MaxMatchesTheLastCycleAt10kHzAnd1500rpm) { run(rt::Worst::kMax, 0.9, 2); }
TEST(CycleEnvelope, CoarseStepsSkipBins) { run(rt::Worst::kMax, 23.7, 3); }

TEST(CycleEnvelope, AStrokeLongExcursionIsHeldForACycle) {
  rt::CycleEnvelope env(rt::Worst::kMax);
  // 0.9°/step: a value of 1 during one 180° stroke (after the first cycle), 0 elsewhere; the
  // envelope stays 1 until that stroke has left the window, 720° after it began (to within
  // one bin).
  double last_one = -1.0;
  for (int k = 0; k < 5000; ++k) {
    const double travel = 0.9 * k;
    const double v = (travel >= 1080.0 && travel < 1260.0) ? 1.0 : 0.0;
    if (env.update(std::fmod(travel, 720.0), v) == 1.0) last_one = travel;
  }
  EXPECT_GE(last_one, 1260.0 + 720.0 - 2 * rt::CycleEnvelope::kBinDeg);
  EXPECT_LE(last_one, 1260.0 + 720.0);
}

TEST(CycleEnvelope, TheFirstCycleAfterAResetIsNotHeld) {
  rt::CycleEnvelope env(rt::Worst::kMax);
  // A start-up transient during the first stroke: passed through, forgotten after it.
  for (int k = 0; k < 200; ++k) {
    const double v = k < 100 ? 0.9 : 0.0;  // the first 90° high
    EXPECT_EQ(env.update(0.9 * k, v), v) << "step " << k;
  }
}

TEST(CycleEnvelope, NaNResetsAndIsPassedOn) {
  rt::CycleEnvelope env(rt::Worst::kMin);
  for (int k = 0; k < 100; ++k) (void)env.update(k * 0.9, 0.1);
  EXPECT_TRUE(std::isnan(env.update(90.0, std::numeric_limits<double>::quiet_NaN())));
  EXPECT_EQ(env.update(90.9, 5.0), 5.0);  // the old 0.1 is forgotten
  EXPECT_TRUE(std::isnan(env.update(std::numeric_limits<double>::infinity(), 1.0)));
}

TEST(CycleEnvelope, ABackwardStepDoesNotRestartTheCycle) {
  rt::CycleEnvelope env(rt::Worst::kMax);
  for (int k = 0; k < 1000; ++k) (void)env.update(std::fmod(0.9 * k, 720.0), 1.0);  // warm-up
  (void)env.update(std::fmod(900.0, 720.0), 7.0);
  for (int k = 1; k < 100; ++k) (void)env.update(std::fmod(900.0 + 0.9 * k, 720.0), 1.0);
  // Encoder noise: a step back by 1.8° into the previous bin.
  EXPECT_EQ(env.update(std::fmod(900.0 + 0.9 * 97, 720.0), 1.0), 7.0);
}

TEST(CycleEnvelope, UpdateAllocatesNothing) {
  rt::CycleEnvelope env(rt::Worst::kMin);
  double acc = 0.0;
  {
    const ringguard::test::NoAllocationScope scope("CycleEnvelope::update");
    for (int k = 0; k < 10000; ++k) acc += env.update(std::fmod(k * 0.9, 720.0), 1.0 + k % 7);
    EXPECT_EQ(scope.allocations(), 0U);
  }
  EXPECT_GT(acc, 0.0);
}
