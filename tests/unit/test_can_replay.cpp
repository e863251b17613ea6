// The replayer (bus/can_replay.hpp): exact pacing in simulated time against the log's own
// offsets; in real time loosely (order, sends never before their deadline, absolute
// deadlines that do not drift behind a slow transport). No tight timing asserts.
#include <gtest/gtest.h>

#include <time.h>

#include <vector>

#include "no_alloc.hpp"
#include "ringguard/bus/can_loopback.hpp"
#include "ringguard/bus/can_replay.hpp"

namespace {

using namespace ringguard::bus;

std::vector<LogRecord> records(const std::vector<std::int64_t>& offsets_us) {
  std::vector<LogRecord> out;
  for (std::size_t i = 0; i < offsets_us.size(); ++i) {
    LogRecord r;
    r.time_ns = 1'700'000'000'000'000'000LL + offsets_us[i] * 1000;
    r.set_interface("vcan0");
    r.frame.can_id = 0x100 + static_cast<std::uint32_t>(i);
    r.frame.len = 1;
    r.frame.data[0] = static_cast<std::uint8_t>(i);
    out.push_back(r);
  }
  return out;
}

struct Recorder {
  std::vector<ReplayEvent> events;
  static void hook(void* ctx, const ReplayEvent& e) noexcept {
    static_cast<Recorder*>(ctx)->events.push_back(e);
  }
};

TEST(CanReplay, SimulatedTimeSendsEachFrameExactlyAtItsOffset) {
  CanLoopbackPair pair(64);
  SimulatedClock clock(5'000);
  CanReplayer replayer(pair.a(), clock);
  const std::vector<std::int64_t> offsets{0, 100, 250, 250, 1'000'000, 1'000'001};
  const auto recs = records(offsets);
  Recorder rec;
  ReplayOptions opt;
  opt.start_delay_ns = 1'000;
  const ReplayResult r = replayer.replay(recs, opt, &Recorder::hook, &rec);
  EXPECT_EQ(r.sent, offsets.size());
  EXPECT_EQ(r.failed, 0U);
  EXPECT_EQ(r.start_ns, 6'000);
  EXPECT_EQ(r.max_lateness_ns, 0);
  ASSERT_EQ(rec.events.size(), offsets.size());
  for (std::size_t i = 0; i < offsets.size(); ++i) {
    EXPECT_EQ(rec.events[i].deadline_ns, 6'000 + offsets[i] * 1000) << i;
    EXPECT_EQ(rec.events[i].sent_ns, rec.events[i].deadline_ns) << i;
  }
  // The frames arrive in order, unchanged.
  TimedFrame tf;
  for (std::size_t i = 0; i < offsets.size(); ++i) {
    ASSERT_EQ(pair.b().receive(tf), RxStatus::kOk);
    EXPECT_EQ(tf.frame, recs[i].frame);
  }
  EXPECT_EQ(clock.now_ns(), 6'000 + 1'000'001'000);
}

TEST(CanReplay, SpeedScalesOffsetsAndOutOfOrderStampsGoAtOnce) {
  CanLoopbackPair pair(64);
  SimulatedClock clock(0);
  CanReplayer replayer(pair.a(), clock);
  const auto recs = records({0, 1000, 500, 3000});  // the third is earlier than the second
  Recorder rec;
  ReplayOptions opt;
  opt.speed = 2.0;
  ASSERT_EQ(replayer.replay(recs, opt, &Recorder::hook, &rec).sent, 4U);
  ASSERT_EQ(rec.events.size(), 4U);
  EXPECT_EQ(rec.events[1].deadline_ns, 500'000);
  EXPECT_EQ(rec.events[2].deadline_ns, 250'000);
  EXPECT_EQ(rec.events[2].sent_ns, 500'000);  // past due: sent at once, order kept
  EXPECT_EQ(rec.events[3].sent_ns, 1'500'000);
  opt.speed = 0.0;
  EXPECT_TRUE(replayer.replay(recs, opt).bad_options);
}

TEST(CanReplay, SkipsErrorFramesAndOtherInterfacesAndCountsFailures) {
  CanLoopbackPair pair(2);  // capacity 2: the third data frame fails with kNoBuffers
  SimulatedClock clock;
  CanReplayer replayer(pair.a(), clock);
  auto recs = records({0, 10, 20, 30, 40});
  recs[1].frame.can_id = kCanErrFlag | kCanErrBusOff;
  recs[1].frame.len = 8;
  recs[3].set_interface("can1");
  ReplayOptions opt;
  opt.only_interface = "vcan0";
  const ReplayResult r = replayer.replay(recs, opt);
  EXPECT_EQ(r.skipped, 2U);
  EXPECT_EQ(r.sent, 2U);
  EXPECT_EQ(r.failed, 1U);
  // With error frames enabled they go out like any frame (vcan accepts them).
  CanLoopbackPair wide(16);
  CanReplayer all(wide.a(), clock);
  opt = ReplayOptions{};
  opt.send_error_frames = true;
  EXPECT_EQ(all.replay(recs, opt).sent, 5U);
}

TEST(CanReplay, SimulatedClockHookSeesEveryAdvance) {
  CanLoopbackPair pair(64);
  SimulatedClock clock(0);
  std::vector<std::int64_t> seen;
  clock.set_hook(
      [](void* ctx, std::int64_t now) noexcept {
        static_cast<std::vector<std::int64_t>*>(ctx)->push_back(now);
      },
      &seen);
  CanReplayer replayer(pair.a(), clock);
  (void)replayer.replay(records({0, 7, 9}));
  EXPECT_EQ(seen, (std::vector<std::int64_t>{0, 7'000, 9'000}));
}

// A transport that takes `delay_ns` of wall time per send (a slow bus or a preempted thread).
class SlowTransport final : public CanTransport {
 public:
  explicit SlowTransport(std::int64_t delay_ns) : delay_ns_(delay_ns) {}
  TxStatus send(const CanFrame&) noexcept override {
    timespec ts{0, static_cast<long>(delay_ns_)};
    nanosleep(&ts, nullptr);
    ++counters_.tx_frames;
    return TxStatus::kOk;
  }
  RxStatus receive(TimedFrame&) noexcept override { return RxStatus::kEmpty; }
  ControllerState controller_state() const noexcept override {
    return ControllerState::kErrorActive;
  }
  const ErrorFrameCounters& error_counters() const noexcept override { return errors_; }
  const TransportCounters& counters() const noexcept override { return counters_; }

 private:
  std::int64_t delay_ns_;
  ErrorFrameCounters errors_{};
  TransportCounters counters_{};
};

TEST(CanReplay, RealTimePacingKeepsOrderAndAbsoluteDeadlines) {
  // 20 frames 5 ms apart onto a transport that needs 4 ms per send. Relative sleeps of the
  // log's gaps would end ≥ 19·5 + 20·4 = 175 ms after the start; absolute deadlines end near
  // 19·5 + 4 = 99 ms. The bound below sits between the two with tens of ms of slack for a
  // loaded machine; no per-frame timing is asserted.
  SlowTransport slow(4'000'000);
  MonotonicClock clock;
  CanReplayer replayer(slow, clock);
  std::vector<std::int64_t> offsets;
  for (int i = 0; i < 20; ++i) offsets.push_back(i * 5000);
  const auto recs = records(offsets);
  Recorder rec;
  rec.events.reserve(32);
  const ReplayResult r = replayer.replay(recs, {}, &Recorder::hook, &rec);
  const std::int64_t end = clock.now_ns();
  ASSERT_EQ(r.sent, 20U);
  ASSERT_EQ(rec.events.size(), 20U);
  for (std::size_t i = 0; i < rec.events.size(); ++i) {
    EXPECT_EQ(rec.events[i].index, i);
    // Deadlines are absolute: t0 + the log offset, whatever happened before.
    EXPECT_EQ(rec.events[i].deadline_ns, r.start_ns + offsets[i] * 1000) << i;
    EXPECT_GE(rec.events[i].sent_ns, rec.events[i].deadline_ns) << i;  // never early
    if (i > 0) {
      EXPECT_GE(rec.events[i].sent_ns, rec.events[i - 1].sent_ns);
    }
  }
  EXPECT_LT(end - r.start_ns, 150'000'000) << "deadlines drifted behind the slow sends";
  EXPECT_GE(end - r.start_ns, 95'000'000);
}

TEST(CanReplay, SimulatedReplayAllocatesNothing) {
  CanLoopbackPair pair(256);
  SimulatedClock clock;
  CanReplayer replayer(pair.a(), clock);
  const auto recs = records({0, 1, 2, 3, 4, 5, 6, 7});
  {
    ringguard::test::NoAllocationScope guard("replay in simulated time");
    (void)replayer.replay(recs);
  }
}

}  // namespace
