// The publish path's queue and doorbell (bus/include/ringguard/bus/dds_queue.hpp): FIFO
// order, capacity, full and empty, against a plain count; several producers at once, each
// producer's items arriving exactly once and in its own order; no lost wake-up.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>
#include <vector>

#include "no_alloc.hpp"
#include "ringguard/bus/dds_queue.hpp"

namespace {

using ringguard::bus::dds::Doorbell;
using ringguard::bus::dds::PublishQueue;

struct Item {
  std::uint32_t producer{0};
  std::uint64_t seq{0};
  double payload[8]{};
};

TEST(DdsPublishQueue, CapacityIsRoundedUpToAPowerOfTwo) {
  EXPECT_EQ(PublishQueue<int>(0).capacity(), 1U);
  EXPECT_EQ(PublishQueue<int>(1).capacity(), 1U);
  EXPECT_EQ(PublishQueue<int>(5).capacity(), 8U);
  EXPECT_EQ(PublishQueue<int>(64).capacity(), 64U);
}

TEST(DdsPublishQueue, FifoFullAndEmpty) {
  PublishQueue<int> q(4);
  int out = -1;
  EXPECT_FALSE(q.try_pop(out));
  EXPECT_EQ(out, -1);
  for (int round = 0; round < 3; ++round) {  // wraps around the ring several times
    for (int i = 0; i < 4; ++i) EXPECT_TRUE(q.try_push(10 * round + i));
    EXPECT_FALSE(q.try_push(99)) << "a full queue must refuse";
    for (int i = 0; i < 4; ++i) {
      ASSERT_TRUE(q.try_pop(out));
      EXPECT_EQ(out, 10 * round + i);
    }
    EXPECT_FALSE(q.try_pop(out));
  }
}

TEST(DdsPublishQueue, PushAndPopDoNotAllocate) {
  PublishQueue<Item> q(16);
  Item in, out;
  EXPECT_NO_ALLOCATION({
    for (int i = 0; i < 100; ++i) {
      (void)q.try_push(in);
      (void)q.try_pop(out);
    }
  });
}

TEST(DdsPublishQueue, ManyProducersEachItemOnceInProducerOrder) {
  constexpr std::uint32_t kProducers = 4;
  constexpr std::uint64_t kPerProducer = 20000;
  PublishQueue<Item> q(64);
  std::atomic<bool> go{false};
  std::vector<std::thread> producers;
  for (std::uint32_t p = 0; p < kProducers; ++p) {
    producers.emplace_back([&, p] {
      while (!go.load()) std::this_thread::yield();
      for (std::uint64_t s = 1; s <= kPerProducer;) {
        Item it;
        it.producer = p;
        it.seq = s;
        it.payload[7] = static_cast<double>(s);
        if (q.try_push(it)) {
          ++s;
        } else {
          std::this_thread::yield();  // full: the consumer catches up
        }
      }
    });
  }
  go.store(true);
  std::vector<std::uint64_t> last(kProducers, 0);
  std::uint64_t total = 0;
  Item it;
  while (total < kProducers * kPerProducer) {
    if (!q.try_pop(it)) {
      std::this_thread::yield();
      continue;
    }
    ASSERT_LT(it.producer, kProducers);
    ASSERT_EQ(it.seq, last[it.producer] + 1) << "producer " << it.producer;
    ASSERT_EQ(it.payload[7], static_cast<double>(it.seq)) << "torn item";
    last[it.producer] = it.seq;
    ++total;
  }
  for (auto& t : producers) t.join();
  EXPECT_FALSE(q.try_pop(it));
  for (std::uint32_t p = 0; p < kProducers; ++p) EXPECT_EQ(last[p], kPerProducer);
}

TEST(DdsDoorbell, WaitTimesOutWithoutARing) {
  Doorbell bell;
  EXPECT_FALSE(bell.wait_for(std::chrono::milliseconds(5)));
  bell.ring();
  bell.ring();  // a second ring while pending is one wake-up
  EXPECT_TRUE(bell.wait_for(std::chrono::seconds(5)));
  EXPECT_FALSE(bell.wait_for(std::chrono::milliseconds(5)));
}

// A producer pushes then rings; the consumer waits, then drains. Whatever the interleaving,
// the consumer must never sleep through a pushed item: each wait is bounded at 10 s, so a
// lost wake-up shows as a stall the test reports (and as the total falling short).
TEST(DdsDoorbell, NoLostWakeUp) {
  constexpr std::uint64_t kItems = 20000;
  PublishQueue<std::uint64_t> q(8);
  Doorbell bell;
  std::thread producer([&] {
    for (std::uint64_t i = 1; i <= kItems;) {
      if (q.try_push(i)) {
        bell.ring();
        ++i;
      } else {
        std::this_thread::yield();
      }
    }
  });
  std::uint64_t got = 0, stalls = 0, v = 0;
  while (got < kItems) {
    bool any = false;
    while (q.try_pop(v)) {
      ASSERT_EQ(v, got + 1);
      ++got;
      any = true;
    }
    if (!any && got < kItems && !bell.wait_for(std::chrono::seconds(10))) {
      ++stalls;  // 10 s without a ring while the producer still had items: lost
      if (!q.try_pop(v)) break;
      ASSERT_EQ(v, got + 1);
      ++got;
    }
  }
  producer.join();
  EXPECT_EQ(stalls, 0U);
  EXPECT_EQ(got, kItems);
}

}  // namespace
