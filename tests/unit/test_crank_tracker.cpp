// Crank-angle tracker (rt/crank_tracker.hpp) against closed-form trajectories —
// θ = θ0 + ω·t and θ = θ0 + ω0·t + ½·α·t², wrapped to [0, 720) — and injected faults whose
// detection step is worked out by hand from the stated rules (jump tolerance, reacquire
// count, stale_after, the first-order slip filter β = 1 − exp(−Δt/τ)).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "ringguard/models/engine_config.hpp"
#include "ringguard/rt/crank_tracker.hpp"

namespace {

using ringguard::models::CrankInputConfig;
using ringguard::rt::ChannelStatus;
using ringguard::rt::CrankEstimate;
using ringguard::rt::CrankTracker;
using ringguard::rt::EncoderSample;
using ringguard::rt::TrackerStatus;

constexpr std::int64_t kUs = 1000;

CrankInputConfig cfg() {
  CrankInputConfig c;
  c.stale_after_s = 0.002;
  c.jump_tolerance_deg = 2.0;
  c.slip_tolerance = 0.05;
  c.slip_time_constant_s = 0.02;
  c.reacquire_samples = 3;
  return c;
}

double wrap(double x) { return x - 720.0 * std::floor(x / 720.0); }

// Smallest angular distance between two angles on the 720° cycle.
double angle_error(double a, double b) {
  const double d = std::fmod(std::abs(a - b), 720.0);
  return std::min(d, 720.0 - d);
}

constexpr double kOmega = 9000.0;  // deg/s = 1500 rpm
constexpr double kTheta0 = 700.0;  // starts just before the wrap

double theta_const(std::int64_t t_ns) { return wrap(kTheta0 + kOmega * 1e-9 * t_ns); }

// Encoder every 100 µs (sample j at j·100 µs), loop steps 50 µs later; the speed channel
// agrees. Valid from the 4th sample (anchor + 3 consistent); then the angle between samples
// is the closed form to rounding, across the 720° wrap.
TEST(CrankTracker, ConstantSpeedClosedForm) {
  CrankTracker tr(cfg());
  double worst = 0.0;
  for (int j = 0; j < 400; ++j) {
    const std::int64_t ts = j * 100 * kUs;
    const EncoderSample s{ts, theta_const(ts)};
    const std::int64_t now = ts + 50 * kUs;
    const CrankEstimate e = tr.update(now, &s, ChannelStatus::kValid, 1500.0, true);
    if (j < 3) {
      EXPECT_EQ(e.status, TrackerStatus::kAcquiring) << j;
      EXPECT_FALSE(e.valid);
    } else {
      EXPECT_EQ(e.status, TrackerStatus::kTracking) << j;
      ASSERT_TRUE(e.valid) << j;
      worst = std::max(worst, angle_error(e.angle_deg, theta_const(now)));
      EXPECT_NEAR(e.speed_deg_per_s, kOmega, 1e-6);
      EXPECT_NEAR(e.speed_rpm(), 1500.0, 1e-6);
    }
    EXPECT_GE(e.angle_deg, 0.0);
    EXPECT_LT(e.angle_deg, 720.0);
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_EQ(tr.counters().jumps, 0U);
}

// Encoder every 4th step: in between the tracker extrapolates.
TEST(CrankTracker, ExtrapolatesBetweenSparseSamples) {
  CrankTracker tr(cfg());
  double worst = 0.0;
  int extrapolating = 0;
  for (int k = 0; k < 800; ++k) {
    const std::int64_t now = k * 100 * kUs;
    const bool sample = k % 4 == 0;
    const EncoderSample s{now - 30 * kUs, theta_const(now - 30 * kUs)};
    const CrankEstimate e =
        tr.update(now, sample ? &s : nullptr, ChannelStatus::kValid, 1500.0, true);
    if (k >= 16) {
      ASSERT_TRUE(e.valid) << k;
      worst = std::max(worst, angle_error(e.angle_deg, theta_const(now)));
      extrapolating += e.status == TrackerStatus::kExtrapolating ? 1 : 0;
    }
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_EQ(extrapolating, 3 * (800 - 16) / 4);
}

// Constant acceleration (6000 → 9000 deg/s over 0.1 s, α = 30000 deg/s²) with uneven sample
// intervals 100, 130, 90 µs: after two intervals the midpoint-speed model is exact.
TEST(CrankTracker, ConstantAccelerationClosedForm) {
  constexpr double kW0 = 6000.0;
  constexpr double kAlpha = 30000.0;
  const auto theta = [](std::int64_t t_ns) {
    const double t = 1e-9 * static_cast<double>(t_ns);
    return wrap(kTheta0 + kW0 * t + 0.5 * kAlpha * t * t);
  };
  const auto omega = [](std::int64_t t_ns) { return kW0 + kAlpha * 1e-9 * t_ns; };
  CrankTracker tr(cfg());
  const std::int64_t gaps[3] = {100 * kUs, 130 * kUs, 90 * kUs};
  std::int64_t ts = 0;
  double worst_angle = 0.0;
  double worst_speed = 0.0;
  for (int j = 0; j < 300; ++j) {
    const EncoderSample s{ts, theta(ts)};
    const std::int64_t now = ts + 70 * kUs;  // 70 µs of extrapolation
    // The speed channel only seeds the first prediction; afterwards it is absent, so the
    // encoder alone carries the speed (and no slip test can run).
    const CrankEstimate e = tr.update(now, &s, ChannelStatus::kValid, omega(0) / 6.0, j == 0);
    if (j >= 3) {
      ASSERT_TRUE(e.valid) << j;
      worst_angle = std::max(worst_angle, angle_error(e.angle_deg, theta(now)));
      worst_speed = std::max(worst_speed, std::abs(e.speed_deg_per_s - omega(now)));
      EXPECT_NEAR(e.accel_deg_per_s2, kAlpha, 1e-3) << j;
    }
    ts += gaps[j % 3];
  }
  EXPECT_LT(worst_angle, 1e-7);
  EXPECT_LT(worst_speed, 1e-4);
  EXPECT_EQ(tr.counters().slips, 0U);
  EXPECT_EQ(tr.counters().jumps, 0U);
}

// A permanent +10° offset from sample 50 (e.g. a lost reference mark): jump at 50, then 3
// consistent samples on the new track: acquiring at 51 and 52, valid at 53.
TEST(CrankTracker, JumpIsDetectedAndReacquired) {
  CrankTracker tr(cfg());
  std::vector<TrackerStatus> st;
  for (int j = 0; j < 60; ++j) {
    const std::int64_t ts = j * 100 * kUs;
    const double offset = j >= 50 ? 10.0 : 0.0;
    const EncoderSample s{ts, wrap(theta_const(ts) + offset)};
    const CrankEstimate e = tr.update(ts, &s, ChannelStatus::kValid, 1500.0, true);
    st.push_back(e.status);
    if (j == 50) {
      EXPECT_FALSE(e.valid);
      EXPECT_NEAR(e.residual_deg, 10.0, 1e-9);
    }
    if (j >= 53) {
      EXPECT_NEAR(angle_error(e.angle_deg, wrap(theta_const(ts) + 10.0)), 0.0, 1e-9);
    }
  }
  EXPECT_EQ(st[49], TrackerStatus::kTracking);
  EXPECT_EQ(st[50], TrackerStatus::kJump);
  EXPECT_EQ(st[51], TrackerStatus::kAcquiring);
  EXPECT_EQ(st[52], TrackerStatus::kAcquiring);
  EXPECT_EQ(st[53], TrackerStatus::kTracking);
  EXPECT_EQ(tr.counters().jumps, 1U);
}

// A single glitched sample: it jumps off (50) and the next one jumps back (51); valid again
// 3 samples after the second anchor, at 54. A residual of 1.9° is within the tolerance.
TEST(CrankTracker, GlitchJumpsTwiceSmallErrorIsTolerated) {
  CrankTracker tr(cfg());
  std::vector<TrackerStatus> st;
  for (int j = 0; j < 60; ++j) {
    const std::int64_t ts = j * 100 * kUs;
    double offset = j == 50 ? -10.0 : 0.0;
    if (j == 30) offset = 1.9;
    const EncoderSample s{ts, wrap(theta_const(ts) + offset)};
    st.push_back(tr.update(ts, &s, ChannelStatus::kValid, 1500.0, true).status);
  }
  EXPECT_EQ(st[30], TrackerStatus::kTracking);
  EXPECT_EQ(st[50], TrackerStatus::kJump);
  EXPECT_EQ(st[51], TrackerStatus::kJump);
  EXPECT_EQ(st[53], TrackerStatus::kAcquiring);
  EXPECT_EQ(st[54], TrackerStatus::kTracking);
  EXPECT_EQ(tr.counters().jumps, 2U);
}

// Dropout after sample 100 (t = 10 ms). Steps at j·100 µs + 50 µs: the gap exceeds 2 ms
// first at j = 120 (2.05 ms); until then the closed form is extrapolated. Samples resume at
// j = 130: a new track, valid at j = 133.
TEST(CrankTracker, DropoutIsLostAfterStaleAfterAndReacquired) {
  CrankTracker tr(cfg());
  std::vector<TrackerStatus> st;
  double worst = 0.0;
  for (int j = 0; j < 140; ++j) {
    const std::int64_t ts = j * 100 * kUs;
    const std::int64_t now = ts + 50 * kUs;
    const bool present = j <= 100 || j >= 130;
    const EncoderSample s{ts, theta_const(ts)};
    const CrankEstimate e =
        tr.update(now, present ? &s : nullptr, ChannelStatus::kValid, 1500.0, true);
    st.push_back(e.status);
    if (j > 100 && j < 120) worst = std::max(worst, angle_error(e.angle_deg, theta_const(now)));
  }
  for (int j = 101; j < 120; ++j) EXPECT_EQ(st[j], TrackerStatus::kExtrapolating) << j;
  for (int j = 120; j < 130; ++j) EXPECT_EQ(st[j], TrackerStatus::kLost) << j;
  EXPECT_EQ(st[130], TrackerStatus::kAcquiring);
  EXPECT_EQ(st[132], TrackerStatus::kAcquiring);
  EXPECT_EQ(st[133], TrackerStatus::kTracking);
  EXPECT_LT(worst, 1e-9);
  EXPECT_EQ(tr.counters().losses, 1U);
}

// The encoder's coupling slips from sample 200 on: it reports 85 % of the true advance
// while the speed channel reads the true 1500 rpm. The filtered encoder speed after m slipped
// intervals is ω(0.85 + 0.15·e^(−m·Δt/τ)) (Δt/τ = 0.005); the slip test fires when
// 0.15(1 − e^(−0.005m)) > 0.05, i.e. m > 200·ln 1.5 = 81.09: m = 82, the sample j = 281.
// The residuals (≤ 0.135°) stay inside the jump tolerance.
TEST(CrankTracker, SlipAgainstTheSpeedChannel) {
  CrankTracker tr(cfg());
  std::vector<TrackerStatus> st;
  double encoder_deg = kTheta0;
  for (int j = 0; j < 300; ++j) {
    const std::int64_t ts = j * 100 * kUs;
    if (j > 0) encoder_deg += (j >= 200 ? 0.85 : 1.0) * kOmega * 1e-4;
    const EncoderSample s{ts, wrap(encoder_deg)};
    st.push_back(tr.update(ts, &s, ChannelStatus::kValid, 1500.0, true).status);
  }
  for (int j = 3; j < 281; ++j) ASSERT_EQ(st[j], TrackerStatus::kTracking) << j;
  for (int j = 281; j < 300; ++j) EXPECT_EQ(st[j], TrackerStatus::kSlip) << j;
  EXPECT_EQ(tr.counters().slips, 1U);
  EXPECT_EQ(tr.counters().jumps, 0U);
}

TEST(CrankTracker, NoSignalAndInvalidEncoderSamples) {
  CrankTracker tr(cfg());
  auto e = tr.update(0, nullptr, ChannelStatus::kNeverReceived, 1500.0, true);
  EXPECT_EQ(e.status, TrackerStatus::kNoSignal);
  EXPECT_FALSE(e.valid);
  for (int j = 0; j < 5; ++j) {
    const EncoderSample s{j * 100 * kUs, theta_const(j * 100 * kUs)};
    e = tr.update(s.time_ns, &s, ChannelStatus::kValid, 1500.0, true);
  }
  EXPECT_TRUE(e.valid);
  // The channel refused the newest sample (NaN): no sample handed over, status says why.
  e = tr.update(500 * kUs, nullptr, ChannelStatus::kNotFinite, 1500.0, true);
  EXPECT_EQ(e.status, TrackerStatus::kEncoderInvalid);
  EXPECT_FALSE(e.valid);
}

}  // namespace
