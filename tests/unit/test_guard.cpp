// The guard's state machine (rt/guard.hpp) against hand-computed timelines from its rules:
// a level becomes active at the first step t with the condition held at every step since t0
// and t − t0 ≥ on_delay; it clears at the first step beyond threshold ∓ deadband (strictly);
// SHUTDOWN latches; reset is refused while the SHUTDOWN condition (without the latch) holds;
// an invalid value or input makes the fail-safe level active within the same step.
// The steps are 100 µs apart: step k is at t = k·100 µs. Every expected step number below is
// worked out from those rules in the comment next to it, not read off a run.
//
// Also here: the configuration's nested-level validation (models::validate), and the
// no-allocation test of guard + inputs + tracker + loop statistics stepped together.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "no_alloc.hpp"
#include "ringguard/models/engine_config.hpp"
#include "ringguard/rt/crank_tracker.hpp"
#include "ringguard/rt/guard.hpp"
#include "ringguard/rt/inputs.hpp"
#include "ringguard/rt/loop_stats.hpp"
#include "ringguard/rt/spsc_queue.hpp"

namespace {

using ringguard::models::EngineConfig;
using ringguard::models::GuardLimit;
using ringguard::rt::AnalogQuantity;
using ringguard::rt::Channel;
using ringguard::rt::ChannelStatus;
using ringguard::rt::Guard;
using ringguard::rt::GuardEvent;
using ringguard::rt::GuardInputs;
using ringguard::rt::GuardLevel;
using ringguard::rt::GuardReason;
using ringguard::rt::quantity_index;
using ringguard::rt::ResetStatus;
using ringguard::rt::SpscQueue;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::int64_t kStep_ns = 100'000;  // 100 µs

std::int64_t t_of(int k) { return k * kStep_ns; }

// Inputs with every quantity comfortably OK and every channel valid.
GuardInputs nominal() {
  GuardInputs in;
  in.at(AnalogQuantity::kFilmRatio) = 5.0;
  in.at(AnalogQuantity::kAsperityShare) = 0.0;
  in.at(AnalogQuantity::kWearRate) = 0.0;
  in.at(AnalogQuantity::kSurfaceTemperature) = 350.0;
  in.at(AnalogQuantity::kThroughWallDelta) = 10.0;
  in.at(AnalogQuantity::kStressRatio) = 0.1;
  in.at(AnalogQuantity::kHeatingRate) = 0.0;
  in.channel.fill(ChannelStatus::kValid);
  return in;
}

EngineConfig sapphire_engine() {
  EngineConfig c;
  c.sapphire.enabled = true;
  return c;
}

// A guard with its event queue; steps one quantity while the others stay nominal.
class Harness {
 public:
  explicit Harness(const EngineConfig& c, std::size_t queue = 256) : q_(queue), g_(c, q_) {}

  GuardLevel step(int k, AnalogQuantity q, double v) {
    GuardInputs in = nominal();
    in.at(q) = v;
    return g_.step(in, t_of(k), 0.5 * k);
  }
  GuardLevel step(int k, const GuardInputs& in) { return g_.step(in, t_of(k), 0.5 * k); }

  std::vector<GuardEvent> drain() {
    std::vector<GuardEvent> out;
    GuardEvent e;
    while (q_.try_pop(e)) out.push_back(e);
    return out;
  }

  Guard& guard() { return g_; }

 private:
  SpscQueue<GuardEvent> q_;
  Guard g_;
};

void expect_event(const GuardEvent& e, int k, std::size_t quantity, GuardLevel from, GuardLevel to,
                  GuardReason reason, double value, double threshold) {
  EXPECT_EQ(e.time_ns, t_of(k));
  EXPECT_EQ(e.crank_deg, 0.5 * k);
  EXPECT_EQ(e.quantity, quantity);
  EXPECT_EQ(e.from, from);
  EXPECT_EQ(e.to, to);
  EXPECT_EQ(e.reason, reason);
  if (std::isnan(value)) {
    EXPECT_TRUE(std::isnan(e.value));
  } else {
    EXPECT_EQ(e.value, value);
  }
  if (std::isnan(threshold)) {
    EXPECT_TRUE(std::isnan(e.threshold));
  } else {
    EXPECT_EQ(e.threshold, threshold);
  }
}

// ---------------------------------------------------------------------------------------
// A HIGH quantity: on-delay, its restart, each raising and clearing transition, deadband.

TEST(Guard, HighQuantityOnDelayDeadbandAndEachTransition) {
  EngineConfig c = sapphire_engine();
  auto& a = c.guard.asperity_share;
  a.warn = GuardLimit{true, 0.3, 1e-3, 0.05};     // on-delay 10 steps
  a.alarm = GuardLimit{true, 0.5, 0.5e-3, 0.05};  // on-delay 5 steps
  a.shutdown.enabled = false;
  Harness h(c);
  const auto q = AnalogQuantity::kAsperityShare;
  const std::size_t qi = quantity_index(q);
  std::vector<GuardLevel> got;
  std::vector<GuardLevel> want;
  const auto run = [&](int k0, int k1, double v, GuardLevel expected) {
    for (int k = k0; k < k1; ++k) {
      got.push_back(h.step(k, q, v));
      want.push_back(expected);
    }
  };
  run(0, 10, 0.2, GuardLevel::kOk);
  // 0.35 > 0.3 from k = 10; broken at k = 15 (0.29 is not beyond): the on-delay restarts.
  run(10, 15, 0.35, GuardLevel::kOk);
  run(15, 16, 0.29, GuardLevel::kOk);
  // From k = 16 unbroken: active at the first k with (k − 16)·100 µs ≥ 1 ms → k = 26.
  run(16, 26, 0.35, GuardLevel::kOk);
  run(26, 30, 0.35, GuardLevel::kWarn);
  // 0.6 > 0.5 from k = 30: ALARM at k = 35 (5 steps = 0.5 ms).
  run(30, 35, 0.6, GuardLevel::kWarn);
  run(35, 40, 0.6, GuardLevel::kAlarm);
  // Inside the ALARM deadband (0.45 … 0.5): stays; 0.44 < 0.45 clears ALARM, WARN stays.
  run(40, 41, 0.46, GuardLevel::kAlarm);
  run(41, 50, 0.44, GuardLevel::kWarn);
  // WARN clears strictly below 0.3 − 0.05: exactly at the clearing point it stays.
  const double warn_clear = 0.3 - 0.05;
  run(50, 51, 0.26, GuardLevel::kWarn);
  run(51, 52, warn_clear, GuardLevel::kWarn);
  run(52, 55, std::nextafter(warn_clear, 0.0), GuardLevel::kOk);
  EXPECT_EQ(got, want);

  const auto ev = h.drain();
  ASSERT_EQ(ev.size(), 4U);
  expect_event(ev[0], 26, qi, GuardLevel::kOk, GuardLevel::kWarn, GuardReason::kExceeded, 0.35,
               0.3);
  expect_event(ev[1], 35, qi, GuardLevel::kWarn, GuardLevel::kAlarm, GuardReason::kExceeded, 0.6,
               0.5);
  expect_event(ev[2], 41, qi, GuardLevel::kAlarm, GuardLevel::kWarn, GuardReason::kCleared, 0.44,
               0.5 - 0.05);
  expect_event(ev[3], 52, qi, GuardLevel::kWarn, GuardLevel::kOk, GuardReason::kCleared,
               std::nextafter(warn_clear, 0.0), warn_clear);
  EXPECT_EQ(ev[0].sequence, 1U);
  EXPECT_EQ(ev[3].sequence, 4U);
  EXPECT_FALSE(h.guard().any_latched());
}

// A value jumping straight into every region: each level runs its own on-delay.
TEST(Guard, LevelsRunIndependentOnDelays) {
  EngineConfig c = sapphire_engine();
  auto& w = c.guard.wear_rate;
  w.warn = GuardLimit{true, 1e-12, 0.8e-3, 0.0};      // 8 steps
  w.alarm = GuardLimit{true, 2e-12, 0.3e-3, 0.0};     // 3 steps
  w.shutdown = GuardLimit{true, 3e-12, 0.5e-3, 0.0};  // 5 steps
  Harness h(c);
  const auto q = AnalogQuantity::kWearRate;
  // 4e-12 from k = 0: ALARM at k = 3, SHUTDOWN at k = 5 (latched), WARN's own activation
  // at k = 8 changes nothing visible.
  std::vector<GuardLevel> got;
  for (int k = 0; k < 10; ++k) got.push_back(h.step(k, q, 4e-12));
  const std::vector<GuardLevel> want{
      GuardLevel::kOk,       GuardLevel::kOk,       GuardLevel::kOk,       GuardLevel::kAlarm,
      GuardLevel::kAlarm,    GuardLevel::kShutdown, GuardLevel::kShutdown, GuardLevel::kShutdown,
      GuardLevel::kShutdown, GuardLevel::kShutdown};
  EXPECT_EQ(got, want);
  const auto ev = h.drain();
  ASSERT_EQ(ev.size(), 2U);
  expect_event(ev[0], 3, quantity_index(q), GuardLevel::kOk, GuardLevel::kAlarm,
               GuardReason::kExceeded, 4e-12, 2e-12);
  expect_event(ev[1], 5, quantity_index(q), GuardLevel::kAlarm, GuardLevel::kShutdown,
               GuardReason::kExceeded, 4e-12, 3e-12);
}

// ---------------------------------------------------------------------------------------
// A LOW quantity, latching, refused and accepted reset.

TEST(Guard, LowQuantityLatchesAndResetIsRefusedWhileTheCausePersists) {
  EngineConfig c = sapphire_engine();
  auto& f = c.guard.film_ratio;
  f.warn = GuardLimit{true, 1.0, 0.0, 0.2};         // clears above 1.2
  f.alarm = GuardLimit{true, 0.7, 0.0, 0.2};        // clears above 0.9
  f.shutdown = GuardLimit{true, 0.5, 0.2e-3, 0.2};  // 2 steps; clears above 0.7
  Harness h(c);
  const auto q = AnalogQuantity::kFilmRatio;
  const std::size_t qi = quantity_index(q);
  Guard& g = h.guard();

  EXPECT_EQ(g.reset(t_of(0), 0.0).status, ResetStatus::kNothingLatched);
  EXPECT_EQ(h.step(0, q, 1.5), GuardLevel::kOk);
  EXPECT_EQ(h.step(1, q, 1.0), GuardLevel::kOk);    // at the threshold: not below it
  EXPECT_EQ(h.step(2, q, 0.9), GuardLevel::kWarn);  // on-delay 0: the same step
  EXPECT_EQ(h.step(3, q, 0.6), GuardLevel::kAlarm);
  EXPECT_EQ(h.step(4, q, 0.4), GuardLevel::kAlarm);     // SHUTDOWN pending since k = 4
  EXPECT_EQ(h.step(5, q, 0.4), GuardLevel::kAlarm);     // 100 µs < 200 µs
  EXPECT_EQ(h.step(6, q, 0.4), GuardLevel::kShutdown);  // 200 µs: active, latched
  EXPECT_TRUE(g.latched(qi));

  // Still below the SHUTDOWN threshold: refused.
  auto r = g.reset(t_of(6), 3.0);
  EXPECT_EQ(r.status, ResetStatus::kCausePersists);
  EXPECT_EQ(r.quantity, qi);
  // Above the threshold but inside its deadband (0.5 … 0.7): the cause persists.
  EXPECT_EQ(h.step(7, q, 0.6), GuardLevel::kShutdown);
  EXPECT_EQ(g.reset(t_of(7), 3.5).status, ResetStatus::kCausePersists);
  // Past 0.7: SHUTDOWN's condition is gone, but the level stays latched until a reset.
  EXPECT_EQ(h.step(8, q, 0.75), GuardLevel::kShutdown);
  EXPECT_EQ(h.step(9, q, 0.75), GuardLevel::kShutdown);
  // Accepted: ALARM (clears above 0.9) and WARN (above 1.2) are still active at 0.75.
  r = g.reset(t_of(9), 4.5);
  EXPECT_EQ(r.status, ResetStatus::kAccepted);
  EXPECT_EQ(g.level(qi), GuardLevel::kAlarm);
  EXPECT_EQ(g.level(), GuardLevel::kAlarm);
  EXPECT_FALSE(g.latched(qi));
  EXPECT_EQ(h.step(10, q, 0.95), GuardLevel::kWarn);
  EXPECT_EQ(h.step(11, q, 1.25), GuardLevel::kOk);

  const auto ev = h.drain();
  ASSERT_EQ(ev.size(), 8U);
  expect_event(ev[0], 2, qi, GuardLevel::kOk, GuardLevel::kWarn, GuardReason::kExceeded, 0.9, 1.0);
  expect_event(ev[1], 3, qi, GuardLevel::kWarn, GuardLevel::kAlarm, GuardReason::kExceeded, 0.6,
               0.7);
  expect_event(ev[2], 6, qi, GuardLevel::kAlarm, GuardLevel::kShutdown, GuardReason::kExceeded, 0.4,
               0.5);
  expect_event(ev[3], 6, qi, GuardLevel::kShutdown, GuardLevel::kShutdown,
               GuardReason::kResetRefused, kNaN, kNaN);
  expect_event(ev[4], 7, qi, GuardLevel::kShutdown, GuardLevel::kShutdown,
               GuardReason::kResetRefused, kNaN, kNaN);
  expect_event(ev[5], 9, qi, GuardLevel::kShutdown, GuardLevel::kAlarm, GuardReason::kReset, kNaN,
               kNaN);
  expect_event(ev[6], 10, qi, GuardLevel::kAlarm, GuardLevel::kWarn, GuardReason::kCleared, 0.95,
               0.7 + 0.2);
  expect_event(ev[7], 11, qi, GuardLevel::kWarn, GuardLevel::kOk, GuardReason::kCleared, 1.25,
               1.0 + 0.2);
}

// One quantity whose cause persists blocks the reset of all; nothing is released.
TEST(Guard, ResetIsAllOrNothing) {
  EngineConfig c = sapphire_engine();
  c.guard.stress_ratio.shutdown = GuardLimit{true, 1.0, 0.0, 0.05};
  c.guard.heating_rate.shutdown = GuardLimit{true, 5.0, 0.0, 0.5};
  c.guard.heating_rate.alarm = GuardLimit{true, 4.0, 0.0, 0.5};
  Harness h(c);
  GuardInputs in = nominal();
  in.at(AnalogQuantity::kStressRatio) = 1.1;
  in.at(AnalogQuantity::kHeatingRate) = 6.0;
  EXPECT_EQ(h.step(0, in), GuardLevel::kShutdown);
  in.at(AnalogQuantity::kStressRatio) = 0.1;  // cause gone; heating rate still 6 K/s
  EXPECT_EQ(h.step(1, in), GuardLevel::kShutdown);
  const auto r = h.guard().reset(t_of(1), 0.0);
  EXPECT_EQ(r.status, ResetStatus::kCausePersists);
  EXPECT_EQ(r.quantity, quantity_index(AnalogQuantity::kHeatingRate));
  EXPECT_TRUE(h.guard().latched(quantity_index(AnalogQuantity::kStressRatio)));
  in.at(AnalogQuantity::kHeatingRate) = 4.4;  // below 5 − 0.5
  EXPECT_EQ(h.step(2, in), GuardLevel::kShutdown);
  EXPECT_EQ(h.guard().reset(t_of(2), 0.0).status, ResetStatus::kAccepted);
  EXPECT_EQ(h.guard().level(), GuardLevel::kAlarm);  // heating rate 4.4 > ALARM's 4 K/s
}

// ---------------------------------------------------------------------------------------
// Fail-safe: NaN, infinite and out-of-range values, invalid and stale channels.

TEST(Guard, NanValueFailsToTheConfiguredLevelWithinOneStep) {
  EngineConfig c = sapphire_engine();
  auto& f = c.guard.film_ratio;
  f.warn = GuardLimit{true, 1.0, 10.0, 0.2};  // on-delays of seconds: the fail-safe ignores them
  f.alarm = GuardLimit{true, 0.7, 10.0, 0.2};
  f.shutdown = GuardLimit{true, 0.5, 10.0, 0.2};
  f.invalid_level = GuardLevel::kAlarm;
  Harness h(c);
  const auto q = AnalogQuantity::kFilmRatio;
  const std::size_t qi = quantity_index(q);
  EXPECT_EQ(h.step(0, q, 2.0), GuardLevel::kOk);
  EXPECT_EQ(h.step(1, q, kNaN), GuardLevel::kAlarm);
  EXPECT_EQ(h.step(2, q, kNaN), GuardLevel::kAlarm);
  // Valid again at 0.95: ALARM clears (0.95 > 0.9), the forced WARN stays (0.95 ≤ 1.2).
  EXPECT_EQ(h.step(3, q, 0.95), GuardLevel::kWarn);
  EXPECT_EQ(h.step(4, q, 1.3), GuardLevel::kOk);
  const auto ev = h.drain();
  ASSERT_EQ(ev.size(), 3U);
  expect_event(ev[0], 1, qi, GuardLevel::kOk, GuardLevel::kAlarm, GuardReason::kInvalidValue, kNaN,
               kNaN);
  expect_event(ev[1], 3, qi, GuardLevel::kAlarm, GuardLevel::kWarn, GuardReason::kCleared, 0.95,
               0.7 + 0.2);
  expect_event(ev[2], 4, qi, GuardLevel::kWarn, GuardLevel::kOk, GuardReason::kCleared, 1.3,
               1.0 + 0.2);
}

TEST(Guard, InvalidValueToShutdownLatchesAndResetNeedsAValidValue) {
  EngineConfig c = sapphire_engine();
  c.guard.surface_temperature.invalid_level = GuardLevel::kShutdown;
  Harness h(c);
  const auto q = AnalogQuantity::kSurfaceTemperature;
  const std::size_t qi = quantity_index(q);
  EXPECT_EQ(h.step(0, q, std::numeric_limits<double>::infinity()), GuardLevel::kShutdown);
  EXPECT_TRUE(h.guard().latched(qi));
  EXPECT_EQ(h.guard().reset(t_of(0), 0.0).status, ResetStatus::kCausePersists);
  EXPECT_EQ(h.step(1, q, 350.0), GuardLevel::kShutdown);  // valid, far below every level
  EXPECT_EQ(h.guard().reset(t_of(1), 0.0).status, ResetStatus::kAccepted);
  EXPECT_EQ(h.guard().level(), GuardLevel::kOk);
}

TEST(Guard, OutOfDomainValuesAreInvalid) {
  // Outside each quantity's range: a share above 1, a negative film ratio, wear rate, ΔT,
  // stress ratio or heating rate, a temperature of 0 K. Each fails to ALARM at once although
  // no threshold is crossed in the alarming direction.
  const std::vector<std::pair<AnalogQuantity, double>> bad{
      {AnalogQuantity::kAsperityShare, 1.5},     {AnalogQuantity::kFilmRatio, -0.1},
      {AnalogQuantity::kWearRate, -1e-12},       {AnalogQuantity::kSurfaceTemperature, 0.0},
      {AnalogQuantity::kThroughWallDelta, -1.0}, {AnalogQuantity::kStressRatio, -0.5},
      {AnalogQuantity::kHeatingRate, -2.0}};
  for (const auto& [q, v] : bad) {
    Harness h(sapphire_engine());
    EXPECT_EQ(h.step(0, nominal()), GuardLevel::kOk);
    EXPECT_EQ(h.step(1, q, v), GuardLevel::kAlarm)
        << ringguard::rt::quantity_name(quantity_index(q));
    const auto ev = h.drain();
    ASSERT_EQ(ev.size(), 1U);
    EXPECT_EQ(ev[0].reason, GuardReason::kInvalidValue);
    EXPECT_EQ(ev[0].value, v);
  }
}

TEST(Guard, InvalidAndStaleChannelsFailWithinOneStepAbsentAndOffDoNot) {
  EngineConfig c = sapphire_engine();
  c.inputs.supplied_film.mode = ringguard::models::InputMode::kOff;
  Harness h(c);
  GuardInputs in = nominal();
  EXPECT_EQ(h.step(0, in), GuardLevel::kOk);
  in.channel[static_cast<std::size_t>(Channel::kCylinderPressure)] = ChannelStatus::kAbsent;
  in.channel[static_cast<std::size_t>(Channel::kSuppliedFilm)] = ChannelStatus::kNotFinite;  // off
  EXPECT_EQ(h.step(1, in), GuardLevel::kOk);
  in.channel[static_cast<std::size_t>(Channel::kSpeed)] = ChannelStatus::kStale;
  EXPECT_EQ(h.step(2, in), GuardLevel::kAlarm);
  in.channel[static_cast<std::size_t>(Channel::kOilTemperature)] = ChannelStatus::kOutOfRange;
  EXPECT_EQ(h.step(3, in), GuardLevel::kAlarm);
  in.channel[static_cast<std::size_t>(Channel::kSpeed)] = ChannelStatus::kValid;
  in.channel[static_cast<std::size_t>(Channel::kOilTemperature)] = ChannelStatus::kValid;
  EXPECT_EQ(h.step(4, in), GuardLevel::kOk);
  const auto ev = h.drain();
  ASSERT_EQ(ev.size(), 4U);
  const std::size_t speed = quantity_index(Channel::kSpeed);
  const std::size_t oil = quantity_index(Channel::kOilTemperature);
  expect_event(ev[0], 2, speed, GuardLevel::kOk, GuardLevel::kAlarm, GuardReason::kInputInvalid,
               1.0, kNaN);
  EXPECT_EQ(ev[0].detail, static_cast<std::uint8_t>(ChannelStatus::kStale));
  expect_event(ev[1], 3, oil, GuardLevel::kOk, GuardLevel::kAlarm, GuardReason::kInputInvalid, 1.0,
               kNaN);
  EXPECT_EQ(ev[1].detail, static_cast<std::uint8_t>(ChannelStatus::kOutOfRange));
  expect_event(ev[2], 4, speed, GuardLevel::kAlarm, GuardLevel::kOk, GuardReason::kInputRestored,
               0.0, kNaN);
  expect_event(ev[3], 4, oil, GuardLevel::kAlarm, GuardLevel::kOk, GuardReason::kInputRestored, 0.0,
               kNaN);
}

TEST(Guard, InvalidInputToShutdownLatches) {
  EngineConfig c = sapphire_engine();
  c.guard.invalid_input_level = GuardLevel::kShutdown;
  Harness h(c);
  GuardInputs in = nominal();
  in.channel[static_cast<std::size_t>(Channel::kCrankAngle)] = ChannelStatus::kTrackerInvalid;
  EXPECT_EQ(h.step(0, in), GuardLevel::kShutdown);
  EXPECT_EQ(h.guard().reset(t_of(0), 0.0).status, ResetStatus::kCausePersists);
  in.channel[static_cast<std::size_t>(Channel::kCrankAngle)] = ChannelStatus::kValid;
  EXPECT_EQ(h.step(1, in), GuardLevel::kShutdown);
  EXPECT_EQ(h.guard().reset(t_of(1), 0.0).status, ResetStatus::kAccepted);
  EXPECT_EQ(h.guard().level(), GuardLevel::kOk);
}

// A NaN sample read through the InputReader reaches the guard in the same step.
TEST(Guard, NanSampleThroughTheReaderFailsInTheSameStep) {
  EngineConfig c = sapphire_engine();
  ringguard::rt::InputMailbox mb;
  ringguard::rt::InputReader reader(mb, c.inputs, 80);
  Harness h(c);
  ringguard::rt::InputSnapshot snap;
  const auto inputs_from = [&](const ringguard::rt::InputSnapshot& s) {
    GuardInputs in = nominal();
    in.channel = s.status;
    in.channel[static_cast<std::size_t>(Channel::kCrankAngle)] = ChannelStatus::kValid;
    return in;
  };
  mb.publish_oil_temperature({t_of(0), 353.15});
  mb.publish_speed({t_of(0), 1500.0});
  reader.read(t_of(0), snap);
  EXPECT_EQ(h.step(0, inputs_from(snap)), GuardLevel::kOk);
  mb.publish_oil_temperature({t_of(1), kNaN});
  mb.publish_speed({t_of(1), 1500.0});
  reader.read(t_of(1), snap);
  EXPECT_EQ(snap.of(Channel::kOilTemperature), ChannelStatus::kNotFinite);
  EXPECT_EQ(h.step(1, inputs_from(snap)), GuardLevel::kAlarm);
}

TEST(Guard, LoopHealthEscalationRaisesTheConfiguredLevel) {
  EngineConfig c = sapphire_engine();
  c.loop.overrun_level = GuardLevel::kWarn;
  Harness h(c);
  GuardInputs in = nominal();
  in.loop_escalated = true;
  EXPECT_EQ(h.step(0, in), GuardLevel::kWarn);
  in.loop_escalated = false;
  EXPECT_EQ(h.step(1, in), GuardLevel::kOk);
  const auto ev = h.drain();
  ASSERT_EQ(ev.size(), 2U);
  EXPECT_EQ(ev[0].reason, GuardReason::kLoopOverruns);
  EXPECT_EQ(ev[0].quantity, ringguard::rt::kLoopHealthIndex);
  EXPECT_EQ(ev[1].reason, GuardReason::kLoopRecovered);
}

TEST(Guard, CanControllerErrorPassiveOrBusOffRaisesLoopHealth) {
  EngineConfig c = sapphire_engine();
  c.loop.overrun_level = GuardLevel::kAlarm;
  Harness h(c);
  GuardInputs in = nominal();
  in.bus_state = 1;  // error warning: the bus is troubled, frames still go out
  EXPECT_EQ(h.step(0, in), GuardLevel::kOk);
  in.bus_state = 3;  // bus-off
  EXPECT_EQ(h.step(1, in), GuardLevel::kAlarm);
  in.bus_state = 2;  // error-passive: still a fault
  EXPECT_EQ(h.step(2, in), GuardLevel::kAlarm);
  in.bus_state = 0;
  EXPECT_EQ(h.step(3, in), GuardLevel::kOk);
  const auto ev = h.drain();
  ASSERT_EQ(ev.size(), 2U);
  EXPECT_EQ(ev[0].reason, GuardReason::kBusFault);
  EXPECT_EQ(ev[0].detail, 3);
  EXPECT_EQ(ev[0].quantity, ringguard::rt::kLoopHealthIndex);
  EXPECT_STREQ(ringguard::rt::guard_reason_name(ev[0].reason), "bus_fault");
  EXPECT_EQ(ev[1].reason, GuardReason::kLoopRecovered);
}

TEST(Guard, SapphireQuantitiesIgnoredWithoutASapphireCylinder) {
  EngineConfig c;  // sapphire disabled
  Harness h(c);
  GuardInputs in = nominal();
  in.at(AnalogQuantity::kSurfaceTemperature) = kNaN;
  in.at(AnalogQuantity::kThroughWallDelta) = 1000.0;
  in.channel[static_cast<std::size_t>(Channel::kIrZones)] = ChannelStatus::kBadCount;
  EXPECT_EQ(h.step(0, in), GuardLevel::kOk);
  in.at(AnalogQuantity::kFilmRatio) = kNaN;  // the ring quantities still are guarded
  EXPECT_EQ(h.step(1, in), GuardLevel::kAlarm);
}

TEST(Guard, FullEventQueueDropsAndCountsNeverBlocks) {
  EngineConfig c = sapphire_engine();
  Harness h(c, 2);
  GuardInputs in = nominal();
  in.channel.fill(ChannelStatus::kStale);  // 7 channels → 7 events in one step
  EXPECT_EQ(h.step(0, in), GuardLevel::kAlarm);
  EXPECT_EQ(h.guard().events_made(), 7U);
  EXPECT_EQ(h.guard().events_dropped(), 5U);
  const auto ev = h.drain();
  ASSERT_EQ(ev.size(), 2U);
  EXPECT_EQ(ev[0].sequence, 1U);
  EXPECT_EQ(ev[1].sequence, 2U);
  EXPECT_EQ(ev[0].quantity, quantity_index(Channel::kCrankAngle));
}

// ---------------------------------------------------------------------------------------
// Configuration: nested levels, fail-safe levels, the sapphire limits (models::validate).

std::vector<std::string> issue_keys(const EngineConfig& c) {
  std::vector<std::string> keys;
  for (const auto& is : ringguard::models::validate(c)) keys.push_back(is.key);
  return keys;
}

EngineConfig valid_engine() {
  EngineConfig c = sapphire_engine();
  c.ring.tangential_tension_N = 10.0;
  c.bore.temperature_axial_K = {{0.0}, {350.0}};
  return c;
}

TEST(GuardConfig, DefaultsAreValidAndNested) { EXPECT_TRUE(issue_keys(valid_engine()).empty()); }

TEST(GuardConfig, NestedThresholdViolationsNameTheStricterLevel) {
  EngineConfig c = valid_engine();
  c.guard.film_ratio.alarm.threshold = 1.1;     // LOW: ALARM must be below WARN's 1.0
  c.guard.asperity_share.alarm.deadband = 0.3;  // clears at 0.2, before WARN's 0.25
  const auto issues = ringguard::models::validate(c);
  ASSERT_EQ(issues.size(), 2U);
  EXPECT_EQ(issues[0].key, "guard.film_ratio.alarm.threshold");
  EXPECT_EQ(issues[0].value, "1.1");
  EXPECT_NE(issues[0].accepted.find("< guard.film_ratio.warn.threshold = 1"), std::string::npos)
      << issues[0].accepted;
  EXPECT_NE(issues[0].accepted.find("nested"), std::string::npos) << issues[0].accepted;
  EXPECT_EQ(issues[1].key, "guard.asperity_share.alarm.deadband");
}

TEST(GuardConfig, DisabledLevelIsSkippedInTheNesting) {
  EngineConfig c = valid_engine();
  c.guard.heating_rate.alarm = GuardLimit{false, 100.0, 0.0, 0.0};  // out of order but off
  EXPECT_TRUE(issue_keys(c).empty());
  c.guard.heating_rate.shutdown.threshold = 2.0;  // now below WARN's 3 K/s
  EXPECT_EQ(issue_keys(c), std::vector<std::string>{"guard.heating_rate.shutdown.threshold"});
}

TEST(GuardConfig, FailSafeLevelsAreAlarmOrShutdown) {
  EngineConfig c = valid_engine();
  c.guard.wear_rate.invalid_level = GuardLevel::kWarn;
  c.guard.invalid_input_level = GuardLevel::kOk;
  EXPECT_EQ(issue_keys(c), (std::vector<std::string>{"guard.wear_rate.invalid_level",
                                                     "guard.invalid_input_level"}));
}

TEST(GuardConfig, SapphireLimitsBoundTheStrictestLevel) {
  EngineConfig c = valid_engine();
  c.sapphire.surface_temperature_limit_K = 418.15;  // below the default SHUTDOWN of 423.15 K
  c.guard.stress_ratio.shutdown.threshold = 1.2;
  EXPECT_EQ(issue_keys(c), (std::vector<std::string>{"guard.surface_temperature.shutdown.threshold",
                                                     "guard.stress_ratio.shutdown.threshold"}));
  c.sapphire.enabled = false;  // no sapphire: its limits do not bind
  EXPECT_TRUE(issue_keys(c).empty());
}

// ---------------------------------------------------------------------------------------
// No heap allocation: guard + inputs + tracker + loop statistics, thousands of steps.

TEST(RtStep, GuardInputsTrackerAndStatsAllocateNothing) {
  EngineConfig c = valid_engine();
  ringguard::rt::InputMailbox mb;
  ringguard::rt::InputReader reader(mb, c.inputs, 80);
  ringguard::rt::CrankTracker tracker(c.inputs.crank_angle);
  ringguard::rt::LoopStats stats(c.loop);
  SpscQueue<GuardEvent> events(64);
  Guard guard(c, events);
  ringguard::rt::InputSnapshot snap;
  ringguard::rt::IrFrame ir;
  ir.count = 80;
  ir.zone_K.fill(340.0);
  constexpr double kOmega_deg_per_s = 9000.0;  // 1500 rpm
  std::uint64_t escalations = 0;
  GuardEvent e;
  {
    ringguard::test::NoAllocationScope scope("rt step");
    for (int k = 0; k < 20000; ++k) {
      const std::int64_t t = t_of(k);
      // The bus side (same thread here, so it is counted too).
      mb.publish_encoder({t, std::fmod(kOmega_deg_per_s * 1e-9 * static_cast<double>(t), 720.0)});
      if (k % 100 == 0) mb.publish_speed({t, 1500.0});
      if (k % 1000 == 0) mb.publish_oil_temperature({t, 353.15});
      if (k % 300 == 0) {
        ir.time_ns = t;
        mb.publish_ir(ir);
      }
      if (k == 10000) mb.publish_command({t, 1, ringguard::rt::CommandCode::kResetGuard});
      // The RT side.
      reader.read(t, snap);
      const auto est =
          tracker.update(t, snap.fresh[0] ? &snap.encoder : nullptr, snap.of(Channel::kCrankAngle),
                         snap.speed_rpm.value, snap.of(Channel::kSpeed) == ChannelStatus::kValid);
      GuardInputs in = nominal();
      in.channel = snap.status;
      if (!est.valid) in.channel[0] = ChannelStatus::kTrackerInvalid;
      in.at(AnalogQuantity::kFilmRatio) = k > 15000 ? 0.3 : 5.0;  // a starvation at the end
      const auto v = stats.record_step(t, t + 2000, t + 5000 + (k % 7 == 0 ? 200000 : 0));
      in.loop_escalated = v.escalated;
      escalations += v.escalated ? 1 : 0;
      guard.step(in, t, est.angle_deg);
      if (snap.command_new) (void)guard.reset(t, est.angle_deg);
      while (events.try_pop(e)) {
      }
    }
  }
  // The run exercised the paths it claims to: tracking, overruns, events, a latch.
  EXPECT_GT(tracker.counters().samples, 19000U);
  EXPECT_GT(stats.counters().overruns, 2000U);
  EXPECT_GT(escalations, 0U);
  EXPECT_GT(guard.events_made(), 2U);
  EXPECT_TRUE(guard.any_latched());
}

}  // namespace
