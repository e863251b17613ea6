// The SPSC queue (rt/spsc_queue.hpp): FIFO order, capacity, wrap-around, and two threads
// passing millions of records with no loss, duplication, reordering or torn record.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>

#include "no_alloc.hpp"
#include "ringguard/rt/spsc_queue.hpp"

namespace {

using ringguard::rt::SpscQueue;

// A record whose two words must agree: a torn copy (half from one push, half from another)
// shows as a mismatch.
struct Record {
  std::uint64_t seq{0};
  std::uint64_t check{0};
};
constexpr std::uint64_t kMix = 0x9e3779b97f4a7c15ULL;
Record make(std::uint64_t i) { return {i, i * kMix}; }

TEST(SpscQueue, FifoCapacityAndWrapAround) {
  SpscQueue<int> q(4);
  EXPECT_EQ(q.capacity(), 4U);
  int out = -1;
  EXPECT_FALSE(q.try_pop(out));
  EXPECT_EQ(out, -1);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(q.try_push(i));
  EXPECT_FALSE(q.try_push(99));  // full: refused, nothing changed
  EXPECT_EQ(q.size_approx(), 4U);
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(q.try_pop(out));
    EXPECT_EQ(out, i);
  }
  EXPECT_FALSE(q.try_pop(out));
  // Many times around the ring, with the fill level changing.
  int next_in = 0;
  int next_out = 0;
  for (int round = 0; round < 1000; ++round) {
    const int n = 1 + round % 4;
    for (int i = 0; i < n; ++i) ASSERT_TRUE(q.try_push(next_in++));
    for (int i = 0; i < n; ++i) {
      ASSERT_TRUE(q.try_pop(out));
      ASSERT_EQ(out, next_out++);
    }
  }
  EXPECT_EQ(q.size_approx(), 0U);
}

TEST(SpscQueue, CapacityZeroIsOne) {
  SpscQueue<int> q(0);
  EXPECT_EQ(q.capacity(), 1U);
  EXPECT_TRUE(q.try_push(1));
  EXPECT_FALSE(q.try_push(2));
}

TEST(SpscQueue, PushAndPopAllocateNothing) {
  SpscQueue<Record> q(8);
  Record r;
  {
    ringguard::test::NoAllocationScope guard("spsc push/pop");
    for (std::uint64_t i = 0; i < 1000; ++i) {
      (void)q.try_push(make(i));
      (void)q.try_pop(r);
    }
  }
  EXPECT_EQ(r.seq, 999U);
}

// The producer retries when full: every one of N records must arrive exactly once, in order.
TEST(SpscQueue, TwoThreadsMillionsOfItemsInOrderNoLossNoDuplicate) {
  constexpr std::uint64_t kN = 2'000'000;
  SpscQueue<Record> q(1024);
  std::atomic<std::uint64_t> refused{0};
  std::thread producer([&] {
    std::uint64_t full = 0;
    for (std::uint64_t i = 1; i <= kN; ++i) {
      // Spin a little, then yield: the consumer may not be running (2 shared cores).
      for (int miss = 0; !q.try_push(make(i)); ++miss) {
        ++full;
        if (miss >= 64) std::this_thread::yield();
      }
    }
    refused = full;
  });
  std::uint64_t expected = 1;
  std::uint64_t bad_order = 0;
  std::uint64_t torn = 0;
  Record r;
  int idle = 0;
  while (expected <= kN) {
    if (!q.try_pop(r)) {
      if (++idle >= 64) {
        std::this_thread::yield();
        idle = 0;
      }
      continue;
    }
    idle = 0;
    bad_order += r.seq != expected ? 1 : 0;
    torn += r.check != r.seq * kMix ? 1 : 0;
    expected = r.seq + 1;
  }
  producer.join();
  EXPECT_EQ(bad_order, 0U);
  EXPECT_EQ(torn, 0U);
  EXPECT_EQ(expected, kN + 1);
  EXPECT_FALSE(q.try_pop(r));  // nothing extra
  ::testing::Test::RecordProperty("producer_found_full", static_cast<int>(refused.load()));
}

// The RT way: the producer never waits, it counts drops. What arrives is strictly increasing
// (no duplicate, no reorder) and arrivals + drops = pushes.
TEST(SpscQueue, DroppingProducerAccountsForEveryItem) {
  constexpr std::uint64_t kN = 1'000'000;
  SpscQueue<Record> q(64);
  std::atomic<bool> done{false};
  std::uint64_t drops = 0;
  std::thread producer([&] {
    for (std::uint64_t i = 1; i <= kN; ++i) {
      if (!q.try_push(make(i))) ++drops;
    }
    done = true;
  });
  std::uint64_t received = 0;
  std::uint64_t last = 0;
  std::uint64_t bad = 0;
  Record r;
  while (true) {
    if (q.try_pop(r)) {
      bad += (r.seq <= last || r.check != r.seq * kMix) ? 1 : 0;
      last = r.seq;
      ++received;
    } else if (done.load()) {
      if (!q.try_pop(r)) break;
      bad += (r.seq <= last || r.check != r.seq * kMix) ? 1 : 0;
      last = r.seq;
      ++received;
    }
  }
  producer.join();
  EXPECT_EQ(bad, 0U);
  EXPECT_EQ(received + drops, kN);
  EXPECT_GT(received, 0U);
}

}  // namespace
