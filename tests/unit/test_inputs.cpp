// Input channels (rt/inputs.hpp): the seqlock mailbox under a writer thread hammering it
// (no torn read may ever be seen), and each channel check against hand-worked cases from the
// stated rules (range, rate of change against the previous sample received, staleness,
// required vs optional, timestamps, array counts, command sequence numbers).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <thread>

#include "no_alloc.hpp"
#include "ringguard/models/engine_config.hpp"
#include "ringguard/rt/inputs.hpp"

namespace {

using ringguard::models::InputMode;
using ringguard::models::InputsConfig;
using ringguard::rt::Channel;
using ringguard::rt::ChannelStatus;
using ringguard::rt::InputMailbox;
using ringguard::rt::InputReader;
using ringguard::rt::InputSnapshot;
using ringguard::rt::IrFrame;
using ringguard::rt::LatestValue;
using ringguard::rt::ReadStatus;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::int64_t kMs = 1'000'000;

TEST(LatestValue, EmptyThenLatestWithVersion) {
  LatestValue<ringguard::rt::ScalarSample> v;
  ringguard::rt::ScalarSample s{7, 7.0};
  std::uint64_t version = 99;
  EXPECT_EQ(v.read(s, version), ReadStatus::kEmpty);
  EXPECT_EQ(s.time_ns, 7);  // untouched
  v.write({1, 10.0});
  v.write({2, 20.0});
  ASSERT_EQ(v.read(s, version), ReadStatus::kOk);
  EXPECT_EQ(s.time_ns, 2);
  EXPECT_EQ(s.value, 20.0);
  EXPECT_EQ(version, 2U);
}

// A writer thread publishes IR frames whose every word is derived from one counter; the
// reader must only ever see frames in which all words agree, with non-decreasing counters.
TEST(LatestValue, NoTornReadUnderAHammeringWriter) {
  LatestValue<IrFrame> slot;
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> written{0};
  std::atomic<int> gap{0};  // the writer's pause: work the compiler keeps
  std::thread writer([&] {
    IrFrame f;
    std::uint64_t i = 0;
    while (!stop.load(std::memory_order_relaxed)) {
      ++i;
      f.time_ns = static_cast<std::int64_t>(i);
      f.count = static_cast<std::uint32_t>(i);
      f.zone_K.fill(static_cast<double>(i));
      slot.write(f);
      written.store(i, std::memory_order_relaxed);
      // Every other write a short gap, as a bus thread has between samples; without any gap
      // a writer that never pauses can starve the reader (it then reports kContended).
      if ((i & 1U) == 0) {
        for (int d = 0; d < 200; ++d) gap.fetch_add(1, std::memory_order_relaxed);
      }
    }
  });
  IrFrame r;
  std::uint64_t version = 0;
  std::uint64_t ok = 0;
  std::uint64_t contended = 0;
  std::uint64_t torn = 0;
  std::uint64_t backwards = 0;
  std::int64_t last = 0;
  // Until the writer has published 20 000 frames and the reader has made 5 000 complete
  // reads (each frame is 258 words, so reads overlap writes often; contended reads are
  // counted), or 10 s have passed.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  for (std::uint64_t reads = 0; ok < 5'000 || written.load() < 20'000; ++reads) {
    if ((reads & 1023U) == 0 && std::chrono::steady_clock::now() > give_up) break;
    const ReadStatus st = slot.read(r, version);
    if (st == ReadStatus::kContended) {
      ++contended;
      continue;
    }
    if (st != ReadStatus::kOk) continue;
    ++ok;
    bool same = static_cast<std::int64_t>(r.count) == (r.time_ns & 0xffffffff);
    for (const double z : r.zone_K) same = same && z == static_cast<double>(r.time_ns);
    torn += same ? 0 : 1;
    backwards += r.time_ns < last ? 1 : 0;
    last = r.time_ns;
    if (version != static_cast<std::uint64_t>(r.time_ns)) ++torn;  // version = publication no.
  }
  stop = true;
  writer.join();
  EXPECT_EQ(torn, 0U);
  EXPECT_EQ(backwards, 0U);
  EXPECT_GE(ok, 5'000U);
  ::testing::Test::RecordProperty("contended_reads", static_cast<int>(contended));
}

// ---------------------------------------------------------------------------------------
// The checks.

InputsConfig config() {
  InputsConfig c;  // the struct defaults, made explicit where a test depends on them
  c.speed = {InputMode::kRequired, 0.0, 3000.0, 20000.0, 0.020};
  c.oil_temperature = {InputMode::kRequired, 253.15, 453.15, 5.0, 1.0};
  c.coolant_temperature = {InputMode::kOptional, 253.15, 393.15, 5.0, 1.0};
  c.cylinder_pressure = {InputMode::kOptional, 1e3, 2e7, 0.0, 0.010};
  c.ir_zones = {InputMode::kOptional, 253.15, 773.15, 50.0, 0.5};
  c.supplied_film = {InputMode::kOff, 0.0, 1e-4, 0.0, 0.5};
  c.crank_angle.stale_after_s = 0.002;
  return c;
}

struct Rig {
  InputMailbox mb;
  InputReader reader;
  InputSnapshot snap;
  explicit Rig(const InputsConfig& c = config(), std::size_t zones = 4) : reader(mb, c, zones) {}
  ChannelStatus read(std::int64_t now, Channel c) {
    reader.read(now, snap);
    return snap.of(c);
  }
};

TEST(InputChecks, RequiredNeverReceivedOptionalAbsentOff) {
  Rig r;
  r.reader.read(0, r.snap);
  EXPECT_EQ(r.snap.of(Channel::kCrankAngle), ChannelStatus::kNeverReceived);
  EXPECT_EQ(r.snap.of(Channel::kSpeed), ChannelStatus::kNeverReceived);
  EXPECT_EQ(r.snap.of(Channel::kOilTemperature), ChannelStatus::kNeverReceived);
  EXPECT_EQ(r.snap.of(Channel::kCoolantTemperature), ChannelStatus::kAbsent);
  EXPECT_EQ(r.snap.of(Channel::kCylinderPressure), ChannelStatus::kAbsent);
  EXPECT_EQ(r.snap.of(Channel::kIrZones), ChannelStatus::kAbsent);
  EXPECT_EQ(r.snap.of(Channel::kSuppliedFilm), ChannelStatus::kOff);
  r.mb.publish_supplied_film({0, kNaN});  // off: never read
  EXPECT_EQ(r.read(1, Channel::kSuppliedFilm), ChannelStatus::kOff);
}

TEST(InputChecks, StalenessRequiredAndOptional) {
  Rig r;
  r.mb.publish_speed({0, 1500.0});
  r.mb.publish_coolant_temperature({0, 350.0});
  EXPECT_EQ(r.read(0, Channel::kSpeed), ChannelStatus::kValid);
  EXPECT_TRUE(r.snap.fresh[static_cast<std::size_t>(Channel::kSpeed)]);
  EXPECT_EQ(r.read(20 * kMs, Channel::kSpeed), ChannelStatus::kValid);  // age = limit: fresh
  EXPECT_FALSE(r.snap.fresh[static_cast<std::size_t>(Channel::kSpeed)]);
  EXPECT_EQ(r.read(20 * kMs + 1, Channel::kSpeed), ChannelStatus::kStale);
  EXPECT_EQ(r.snap.speed_rpm.value, 1500.0);  // the last accepted value stays
  EXPECT_EQ(r.read(1000 * kMs, Channel::kCoolantTemperature), ChannelStatus::kValid);
  EXPECT_EQ(r.read(1000 * kMs + 1, Channel::kCoolantTemperature), ChannelStatus::kAbsent);
  r.mb.publish_speed({30 * kMs, 1510.0});
  EXPECT_EQ(r.read(30 * kMs, Channel::kSpeed), ChannelStatus::kValid);
}

TEST(InputChecks, RangeNotFiniteAndStickyUntilAGoodSample) {
  Rig r;
  r.mb.publish_oil_temperature({0, 353.15});
  EXPECT_EQ(r.read(0, Channel::kOilTemperature), ChannelStatus::kValid);
  r.mb.publish_oil_temperature({100 * kMs, 453.16});  // above 453.15
  EXPECT_EQ(r.read(100 * kMs, Channel::kOilTemperature), ChannelStatus::kOutOfRange);
  EXPECT_EQ(r.snap.oil_temperature_K.value, 353.15);  // the refused value is not handed out
  EXPECT_EQ(r.read(150 * kMs, Channel::kOilTemperature), ChannelStatus::kOutOfRange);  // sticky
  r.mb.publish_oil_temperature({200 * kMs, kNaN});
  EXPECT_EQ(r.read(200 * kMs, Channel::kOilTemperature), ChannelStatus::kNotFinite);
  r.mb.publish_oil_temperature({300 * kMs, 453.15});  // at the limit: accepted
  EXPECT_EQ(r.read(300 * kMs, Channel::kOilTemperature), ChannelStatus::kValid);
  r.mb.publish_oil_temperature({400 * kMs, 253.14});
  EXPECT_EQ(r.read(400 * kMs, Channel::kOilTemperature), ChannelStatus::kOutOfRange);
  EXPECT_EQ(r.reader.counters().rejected[static_cast<std::size_t>(Channel::kOilTemperature)], 3U);
}

// Speed: 20000 rpm/s over 10 ms allows 200 rpm. A real step fails once (the next sample is
// compared with the refused one), a spike fails on its way up and on its way back.
TEST(InputChecks, RateOfChangeAgainstThePreviousSampleReceived) {
  Rig r;
  const auto at = [&](int k, double rpm) {
    r.mb.publish_speed({k * 10 * kMs, rpm});
    return r.read(k * 10 * kMs, Channel::kSpeed);
  };
  EXPECT_EQ(at(0, 1500.0), ChannelStatus::kValid);
  EXPECT_EQ(at(1, 1700.0), ChannelStatus::kValid);         // Δ = 200: at the limit
  EXPECT_EQ(at(2, 1901.0), ChannelStatus::kRateExceeded);  // Δ = 201
  EXPECT_EQ(at(3, 1901.0), ChannelStatus::kValid);         // Δ = 0 from the refused sample
  EXPECT_EQ(at(4, 2901.0), ChannelStatus::kRateExceeded);  // spike up
  EXPECT_EQ(at(5, 1901.0), ChannelStatus::kRateExceeded);  // and back
  EXPECT_EQ(at(6, 1901.0), ChannelStatus::kValid);
  EXPECT_EQ(r.snap.speed_rpm.value, 1901.0);
}

TEST(InputChecks, TimestampsMustIncreaseAndNotComeFromTheFuture) {
  Rig r;
  r.mb.publish_speed({10 * kMs, 1500.0});
  EXPECT_EQ(r.read(10 * kMs, Channel::kSpeed), ChannelStatus::kValid);
  r.mb.publish_speed({10 * kMs, 1500.0});  // a new publication with the same time
  EXPECT_EQ(r.read(11 * kMs, Channel::kSpeed), ChannelStatus::kBadTimestamp);
  r.mb.publish_speed({12 * kMs, 1500.0});
  EXPECT_EQ(r.read(12 * kMs, Channel::kSpeed), ChannelStatus::kValid);
  // Ahead of the reader's clock by less than stale_after (20 ms): accepted (bus stamp skew);
  // by more: refused.
  r.mb.publish_speed({30 * kMs, 1500.0});
  EXPECT_EQ(r.read(13 * kMs, Channel::kSpeed), ChannelStatus::kValid);
  r.mb.publish_speed({60 * kMs, 1500.0});
  EXPECT_EQ(r.read(35 * kMs, Channel::kSpeed), ChannelStatus::kBadTimestamp);
}

TEST(InputChecks, CrankAngleRangeIsHalfOpen) {
  Rig r;
  r.mb.publish_encoder({0, 719.9});
  EXPECT_EQ(r.read(0, Channel::kCrankAngle), ChannelStatus::kValid);
  r.mb.publish_encoder({100'000, 720.0});
  EXPECT_EQ(r.read(100'000, Channel::kCrankAngle), ChannelStatus::kOutOfRange);
  r.mb.publish_encoder({200'000, 0.0});
  EXPECT_EQ(r.read(200'000, Channel::kCrankAngle), ChannelStatus::kValid);
  EXPECT_EQ(r.read(200'000 + 2 * kMs + 1, Channel::kCrankAngle), ChannelStatus::kStale);
}

TEST(InputChecks, IrFrameCountRangeAndPerZoneRate) {
  Rig r;  // 4 zones; 50 K/s per zone
  IrFrame f;
  f.count = 4;
  f.zone_K = {};
  for (std::size_t i = 0; i < 4; ++i) f.zone_K[i] = 340.0 + static_cast<double>(i);
  f.time_ns = 0;
  r.mb.publish_ir(f);
  EXPECT_EQ(r.read(0, Channel::kIrZones), ChannelStatus::kValid);
  f.time_ns = 100 * kMs;  // 0.1 s: 5 K allowed per zone
  f.zone_K[2] += 5.0;
  r.mb.publish_ir(f);
  EXPECT_EQ(r.read(100 * kMs, Channel::kIrZones), ChannelStatus::kValid);
  f.time_ns = 200 * kMs;
  f.zone_K[3] += 5.5;
  r.mb.publish_ir(f);
  EXPECT_EQ(r.read(200 * kMs, Channel::kIrZones), ChannelStatus::kRateExceeded);
  f.time_ns = 300 * kMs;
  f.count = 5;
  r.mb.publish_ir(f);
  EXPECT_EQ(r.read(300 * kMs, Channel::kIrZones), ChannelStatus::kBadCount);
  f.time_ns = 400 * kMs;
  f.count = 4;
  f.zone_K[0] = 900.0;  // above 773.15 K
  r.mb.publish_ir(f);
  EXPECT_EQ(r.read(400 * kMs, Channel::kIrZones), ChannelStatus::kOutOfRange);
}

TEST(InputChecks, PressureBlockCountAngleAndRange) {
  Rig r;
  ringguard::rt::PressureBlock b;
  b.count = 3;
  b.crank_deg = {};
  b.pressure_Pa = {};
  b.crank_deg[0] = 358.0;
  b.crank_deg[1] = 359.0;
  b.crank_deg[2] = 360.0;
  b.pressure_Pa[0] = 2.0e6;
  b.pressure_Pa[1] = 2.05e6;
  b.pressure_Pa[2] = 2.1e6;
  b.time_ns = 0;
  r.mb.publish_cylinder_pressure(b);
  EXPECT_EQ(r.read(0, Channel::kCylinderPressure), ChannelStatus::kValid);
  EXPECT_EQ(r.snap.cylinder_pressure.pressure_Pa[2], 2.1e6);
  b.time_ns = kMs;
  b.count = 0;
  r.mb.publish_cylinder_pressure(b);
  EXPECT_EQ(r.read(kMs, Channel::kCylinderPressure), ChannelStatus::kBadCount);
  b.time_ns = 2 * kMs;
  b.count = 3;
  b.crank_deg[1] = kNaN;
  r.mb.publish_cylinder_pressure(b);
  EXPECT_EQ(r.read(2 * kMs, Channel::kCylinderPressure), ChannelStatus::kNotFinite);
  b.time_ns = 3 * kMs;
  b.crank_deg[1] = 359.0;
  b.pressure_Pa[1] = 3e7;
  r.mb.publish_cylinder_pressure(b);
  EXPECT_EQ(r.read(3 * kMs, Channel::kCylinderPressure), ChannelStatus::kOutOfRange);
  // Optional channel: a bad sample is invalid, silence afterwards is still the bad sample's
  // verdict (sticky), and a good one brings it back; stale then means absent.
  b.time_ns = 4 * kMs;
  b.pressure_Pa[1] = 2.05e6;
  r.mb.publish_cylinder_pressure(b);
  EXPECT_EQ(r.read(4 * kMs, Channel::kCylinderPressure), ChannelStatus::kValid);
  EXPECT_EQ(r.read(14 * kMs + 1, Channel::kCylinderPressure), ChannelStatus::kAbsent);
}

TEST(InputChecks, CommandsBySequenceNumber) {
  Rig r;
  r.reader.read(0, r.snap);
  EXPECT_FALSE(r.snap.command_new);
  r.mb.publish_command({0, 1, ringguard::rt::CommandCode::kResetGuard});
  r.reader.read(1, r.snap);
  EXPECT_TRUE(r.snap.command_new);
  EXPECT_EQ(r.snap.command.sequence, 1U);
  EXPECT_EQ(r.snap.commands_missed, 0U);
  r.reader.read(2, r.snap);
  EXPECT_FALSE(r.snap.command_new);  // the same command is not new twice
  r.mb.publish_command({3, 2, ringguard::rt::CommandCode::kResetGuard});
  r.mb.publish_command({3, 3, ringguard::rt::CommandCode::kResetGuard});
  r.mb.publish_command({3, 5, ringguard::rt::CommandCode::kResetGuard});
  r.reader.read(4, r.snap);
  EXPECT_TRUE(r.snap.command_new);
  EXPECT_EQ(r.snap.command.sequence, 5U);
  EXPECT_EQ(r.snap.commands_missed, 3U);  // 2, 3 and 4 never seen
  EXPECT_EQ(r.reader.counters().commands, 2U);
  EXPECT_EQ(r.reader.counters().commands_missed, 3U);
}

TEST(InputChecks, ReadAllocatesNothing) {
  Rig r;
  IrFrame f;
  f.count = 4;
  f.zone_K.fill(340.0);
  {
    ringguard::test::NoAllocationScope guard("input read");
    for (int k = 0; k < 5000; ++k) {
      const std::int64_t t = k * 100'000;
      r.mb.publish_encoder({t, std::fmod(0.9 * k, 720.0)});
      r.mb.publish_speed({t, 1500.0});
      f.time_ns = t;
      r.mb.publish_ir(f);
      r.reader.read(t, r.snap);
    }
  }
  EXPECT_EQ(r.snap.of(Channel::kIrZones), ChannelStatus::kValid);
}

}  // namespace
