// Loop statistics (rt/loop_stats.hpp) with synthetic timings, and the clock seam
// (rt/clock.hpp). Expected numbers are worked out by hand from the stated rules: a
// percentile is the upper edge of the bin holding the ⌈p·n⌉-th smallest sample; a step
// overruns when it ends after deadline + period; kSkip's next deadline is the first grid
// point after the end.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "no_alloc.hpp"
#include "ringguard/models/engine_config.hpp"
#include "ringguard/rt/clock.hpp"
#include "ringguard/rt/loop_stats.hpp"

namespace {

using ringguard::models::LoopConfig;
using ringguard::models::OverrunPolicy;
using ringguard::rt::Histogram;
using ringguard::rt::LoopStats;
using ringguard::rt::SimulatedClock;
using ringguard::rt::SleepStatus;

constexpr std::int64_t kUs = 1000;

TEST(Histogram, PercentilesAreUpperBinEdges) {
  Histogram h(1 * kUs, 1000);                            // 1 µs bins up to 1 ms
  EXPECT_EQ(h.percentile_ns(0.5), 0);                    // empty
  for (int i = 0; i < 90; ++i) h.record(500);            // bin 0
  for (int i = 0; i < 9; ++i) h.record(10 * kUs + 500);  // bin 10
  h.record(500 * kUs + 500);                             // bin 500
  ASSERT_EQ(h.count(), 100U);
  // Ranks: p50 → 50th (bin 0), p90 → 90th (bin 0), p91 → 91st (bin 10), p99 → 99th
  // (bin 10), p100 → 100th (bin 500).
  EXPECT_EQ(h.percentile_ns(0.0), 1 * kUs);
  EXPECT_EQ(h.percentile_ns(0.5), 1 * kUs);
  EXPECT_EQ(h.percentile_ns(0.9), 1 * kUs);
  EXPECT_EQ(h.percentile_ns(0.91), 11 * kUs);
  EXPECT_EQ(h.percentile_ns(0.99), 11 * kUs);
  EXPECT_EQ(h.percentile_ns(1.0), 501 * kUs);
  EXPECT_EQ(h.min_ns(), 500);
  EXPECT_EQ(h.max_ns(), 500 * kUs + 500);
  // Mean: (90·500 + 9·10500 + 500500)/100 = (45000 + 94500 + 500500)/100 = 6400 ns.
  EXPECT_DOUBLE_EQ(h.mean_ns(), 6400.0);
  EXPECT_EQ(h.bins()[0], 90U);
  EXPECT_EQ(h.bins()[10], 9U);
  EXPECT_EQ(h.bins()[500], 1U);
}

TEST(Histogram, OverflowBinReportsTheMaximumAndNegativesGoToBinZero) {
  Histogram h(1 * kUs, 10);  // the last bin collects ≥ 9 µs
  h.record(-5);
  h.record(3 * kUs);
  h.record(2500 * kUs);
  EXPECT_EQ(h.bins()[0], 1U);
  EXPECT_EQ(h.bins()[9], 1U);
  EXPECT_EQ(h.percentile_ns(1.0), 2500 * kUs);  // overflow: the largest sample itself
  EXPECT_EQ(h.percentile_ns(0.5), 4 * kUs);     // 2nd of 3: bin 3 → upper edge 4 µs
  EXPECT_EQ(h.min_ns(), -5);
  h.clear();
  EXPECT_EQ(h.count(), 0U);
  EXPECT_EQ(h.percentile_ns(0.99), 0);
}

LoopConfig loop(OverrunPolicy p, int n = 3, int m = 10) {
  LoopConfig c;
  c.step_period_s = 100e-6;
  c.overrun_policy = p;
  c.overrun_escalate_count = n;
  c.overrun_window_steps = m;
  c.histogram_bin_s = 1e-6;
  c.histogram_bins = 1000;
  return c;
}

TEST(LoopStats, LatencyComputeAndOverrunDefinition) {
  LoopStats s(loop(OverrunPolicy::kCount));
  // Ends exactly at the next deadline: not an overrun (it must end *after* it).
  auto v = s.record_step(0, 5 * kUs, 100 * kUs);
  EXPECT_FALSE(v.overrun);
  EXPECT_EQ(v.next_deadline_ns, 100 * kUs);
  v = s.record_step(100 * kUs, 107 * kUs, 200 * kUs + 1);
  EXPECT_TRUE(v.overrun);
  EXPECT_EQ(v.next_deadline_ns, 200 * kUs);  // kCount keeps the grid
  EXPECT_EQ(v.skipped_periods, 0);
  EXPECT_FALSE(v.escalated);  // kCount never escalates
  EXPECT_EQ(s.wake_latency().count(), 2U);
  EXPECT_EQ(s.wake_latency().max_ns(), 7 * kUs);
  EXPECT_EQ(s.compute_time().min_ns(), 93 * kUs + 1);
  EXPECT_EQ(s.compute_time().max_ns(), 95 * kUs);
  EXPECT_EQ(s.counters().overruns, 1U);
}

TEST(LoopStats, SkipPolicyJumpsToTheFirstDeadlineAfterTheEnd) {
  LoopStats s(loop(OverrunPolicy::kSkip));
  // Ends at 250 µs: deadlines 100 and 200 µs are past → next 300 µs, 2 skipped.
  auto v = s.record_step(0, 5 * kUs, 250 * kUs);
  EXPECT_TRUE(v.overrun);
  EXPECT_EQ(v.next_deadline_ns, 300 * kUs);
  EXPECT_EQ(v.skipped_periods, 2);
  // Ends exactly on 200 µs (> 100 µs: an overrun): the first deadline after it is 300 µs.
  v = s.record_step(1000 * kUs, 1000 * kUs, 1200 * kUs);
  EXPECT_EQ(v.next_deadline_ns, 1300 * kUs);
  EXPECT_EQ(v.skipped_periods, 2);
  EXPECT_EQ(s.counters().skipped_periods, 4U);
  EXPECT_FALSE(v.escalated);
}

// N = 3 overruns within the last M = 10 steps escalate; the window forgets step by step.
TEST(LoopStats, EscalatesAfterNOverrunsInAWindowOfMSteps) {
  LoopStats s(loop(OverrunPolicy::kEscalate, 3, 10));
  std::vector<bool> escalated;
  for (int k = 0; k < 14; ++k) {
    const std::int64_t d = k * 100 * kUs;
    const bool slow = k == 0 || k == 4 || k == 8;
    const auto v = s.record_step(d, d + 2 * kUs, d + (slow ? 150 : 20) * kUs);
    escalated.push_back(v.escalated);
  }
  // Overruns at steps 0, 4, 8: the third arrives at step 8 (window 0 … 8) → escalated from 8;
  // at step 10 the window is 1 … 10 and holds 2 → not escalated any more.
  const std::vector<bool> want{false, false, false, false, false, false, false,
                               false, true,  true,  false, false, false, false};
  EXPECT_EQ(escalated, want);
  EXPECT_EQ(s.counters().escalations, 1U);
  EXPECT_EQ(s.counters().overruns, 3U);
  EXPECT_EQ(s.counters().overruns_in_window, 2U);  // window 4 … 13 holds steps 4 and 8
}

TEST(LoopStats, RecordStepAllocatesNothing) {
  LoopStats s(loop(OverrunPolicy::kEscalate, 5, 100));
  {
    ringguard::test::NoAllocationScope guard("loop stats");
    for (int k = 0; k < 10000; ++k) {
      const std::int64_t d = k * 100 * kUs;
      (void)s.record_step(d, d + (k % 13) * kUs, d + (k % 97 == 0 ? 300 : 30) * kUs);
    }
  }
  EXPECT_EQ(s.counters().steps, 10000U);
}

// ---------------------------------------------------------------------------------------
// Clocks.

TEST(SimulatedClock, StepLockedSleepLatencyAndAdvance) {
  SimulatedClock c(1000);
  EXPECT_EQ(c.now_ns(), 1000);
  EXPECT_EQ(c.sleep_until(500), SleepStatus::kDeadlinePassed);
  EXPECT_EQ(c.sleep_until(1000), SleepStatus::kDeadlinePassed);
  EXPECT_EQ(c.now_ns(), 1000);
  EXPECT_EQ(c.sleep_until(2000), SleepStatus::kSlept);
  EXPECT_EQ(c.now_ns(), 2000);
  c.set_wake_latency(30);
  EXPECT_EQ(c.sleep_until(3000), SleepStatus::kSlept);
  EXPECT_EQ(c.now_ns(), 3030);
  c.advance(-5);  // time never runs back
  EXPECT_EQ(c.now_ns(), 3030);
  c.advance(100);
  EXPECT_EQ(c.now_ns(), 3130);
  c.set_wake_latency(-7);
  EXPECT_EQ(c.sleep_until(4000), SleepStatus::kSlept);
  EXPECT_EQ(c.now_ns(), 4000);
  EXPECT_EQ(c.sleeps(), 3U);
}

// A step-locked loop on simulated time: the statistics see exactly the injected timings, and
// an injected slow step is an overrun that escalates (N = 1) and skips as kEscalate says.
TEST(SimulatedClock, DrivesALoopWithAnInjectedSlowStep) {
  SimulatedClock clock(0);
  clock.set_wake_latency(3 * kUs);
  LoopStats s(loop(OverrunPolicy::kEscalate, 1, 100));
  ringguard::rt::Clock& c = clock;  // the loop sees only the seam
  std::int64_t deadline = 100 * kUs;
  std::vector<std::int64_t> deadlines;
  bool escalated_at_slow = false;
  for (int k = 0; k < 10; ++k) {
    deadlines.push_back(deadline);
    (void)c.sleep_until(deadline);
    const std::int64_t wake = c.now_ns();
    clock.advance(k == 5 ? 350 * kUs : 40 * kUs);  // the step's work; step 5 is slow
    const auto v = s.record_step(deadline, wake, c.now_ns());
    if (k == 5) escalated_at_slow = v.escalated && v.overrun;
    deadline = v.next_deadline_ns;
  }
  // Deadlines 100 … 600 µs; step 5 (deadline 600) ends at 600 + 3 + 350 = 953 µs → next is
  // the first grid point after it, 1000 µs (700, 800, 900 skipped); then 1100, 1200, 1300.
  const std::vector<std::int64_t> want{100 * kUs, 200 * kUs,  300 * kUs,  400 * kUs,  500 * kUs,
                                       600 * kUs, 1000 * kUs, 1100 * kUs, 1200 * kUs, 1300 * kUs};
  EXPECT_EQ(deadlines, want);
  EXPECT_TRUE(escalated_at_slow);
  EXPECT_EQ(s.counters().overruns, 1U);
  EXPECT_EQ(s.counters().skipped_periods, 3U);
  EXPECT_EQ(s.wake_latency().min_ns(), 3 * kUs);
  EXPECT_EQ(s.wake_latency().max_ns(), 3 * kUs);
  EXPECT_EQ(s.compute_time().max_ns(), 350 * kUs);
}

// The wall clock's contract (no timing is asserted beyond "not before the deadline").
TEST(WallClock, MonotonicAndNeverWakesBeforeTheDeadline) {
  ringguard::rt::WallClock c;
  const std::int64_t a = c.now_ns();
  const std::int64_t b = c.now_ns();
  EXPECT_GE(b, a);
  const std::int64_t deadline = c.now_ns() + 200 * kUs;
  EXPECT_EQ(c.sleep_until(deadline), SleepStatus::kSlept);
  EXPECT_GE(c.now_ns(), deadline);
  EXPECT_EQ(c.sleep_until(a), SleepStatus::kDeadlinePassed);
}

}  // namespace
