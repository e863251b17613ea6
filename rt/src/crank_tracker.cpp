// Crank-angle tracker (crank_tracker.hpp states the model and the fault rules).
#include "ringguard/rt/crank_tracker.hpp"

#include <algorithm>
#include <cmath>

namespace ringguard::rt {

namespace {

constexpr double kCycle_deg = 720.0;
constexpr double kHalfCycle_deg = 360.0;
constexpr double kDegPerSPerRpm = 6.0;  // 360°/60 s
constexpr double kMinSlipReference_deg_per_s =
    60.0;  // 10 rpm: below it the test is relative to this
constexpr double kSecondsPerNs = 1e-9;
// g-h-k gains of the critically damped (fading-memory) filter with discount θ = 0.9
// (Brookner, Tracking and Kalman Filtering Made Easy, 1998, §1.2): g = 1 − θ³,
// h = 1.5(1 − θ)²(1 + θ), 2k = 0.5(1 − θ)³; a memory of ≈ 1/(1 − θ) = 10 samples.
constexpr double kDiscount = 0.9;
constexpr double kGainAngle = 1.0 - kDiscount * kDiscount * kDiscount;
constexpr double kGainSpeed = 1.5 * (1.0 - kDiscount) * (1.0 - kDiscount) * (1.0 + kDiscount);
constexpr double kGainAccel = 0.5 * (1.0 - kDiscount) * (1.0 - kDiscount) * (1.0 - kDiscount);

// x into [0, 720).
double wrap_cycle(double x) noexcept {
  double r = x - kCycle_deg * std::floor(x / kCycle_deg);
  if (r >= kCycle_deg) r -= kCycle_deg;  // x slightly below a multiple of 720 rounds up
  return r;
}

// x into [−360, 360).
double wrap_half(double x) noexcept {
  return x - kCycle_deg * std::floor((x + kHalfCycle_deg) / kCycle_deg);
}

}  // namespace

const char* tracker_status_name(TrackerStatus s) noexcept {
  switch (s) {
    case TrackerStatus::kTracking:
      return "tracking";
    case TrackerStatus::kExtrapolating:
      return "extrapolating";
    case TrackerStatus::kNoSignal:
      return "no_signal";
    case TrackerStatus::kAcquiring:
      return "acquiring";
    case TrackerStatus::kJump:
      return "jump";
    case TrackerStatus::kSlip:
      return "slip";
    case TrackerStatus::kLost:
      return "lost";
    case TrackerStatus::kEncoderInvalid:
      return "encoder_invalid";
  }
  return "?";
}

CrankTracker::CrankTracker(const models::CrankInputConfig& cfg) noexcept
    : jump_tol_deg_(cfg.jump_tolerance_deg),
      slip_tol_(cfg.slip_tolerance),
      slip_tau_s_(cfg.slip_time_constant_s),
      stale_ns_(static_cast<std::int64_t>(std::llround(cfg.stale_after_s * 1e9))),
      reacquire_(cfg.reacquire_samples) {}

double CrankTracker::predict_advance_deg(double tau_s) const noexcept {
  return have_speed_ ? omega_ * tau_s + 0.5 * alpha_ * tau_s * tau_s : 0.0;
}

void CrankTracker::start_track(const EncoderSample& s, double speed_rpm,
                               bool speed_valid) noexcept {
  anchored_ = true;
  lost_ = false;
  anchor_deg_ = s.angle_deg;
  anchor_ns_ = s.time_ns;
  raw_deg_ = s.angle_deg;
  have_speed_ = speed_valid;
  omega_ = speed_valid ? speed_rpm * kDegPerSPerRpm : 0.0;
  alpha_ = 0.0;
  intervals_ = 0;
  consistent_ = 0;
  slipping_ = false;
}

CrankEstimate CrankTracker::update(std::int64_t now_ns, const EncoderSample* sample,
                                   ChannelStatus encoder_status, double speed_rpm,
                                   bool speed_valid) noexcept {
  const bool speed_ok = speed_valid && std::isfinite(speed_rpm);
  bool jumped = false;
  double residual = 0.0;
  if (sample != nullptr) {
    ++counters_.samples;
    const std::int64_t gap_ns = sample->time_ns - anchor_ns_;
    if (!anchored_ || lost_ || gap_ns > stale_ns_) {
      if (anchored_ && !lost_) ++counters_.losses;  // the gap was never seen as a loss
      start_track(*sample, speed_rpm, speed_ok);
    } else if (gap_ns > 0) {
      const double dt_s = static_cast<double>(gap_ns) * kSecondsPerNs;
      const double predicted_deg = predict_advance_deg(dt_s);
      // Without a speed yet, the whole advance is unknown: assume forward rotation.
      residual = have_speed_ ? wrap_half(sample->angle_deg - (anchor_deg_ + predicted_deg))
                             : wrap_cycle(sample->angle_deg - anchor_deg_);
      if (have_speed_ && std::abs(residual) > jump_tol_deg_) {
        ++counters_.jumps;
        jumped = true;
        anchor_deg_ = sample->angle_deg;  // re-anchor on it, keep ω, drop α, bootstrap again
        anchor_ns_ = sample->time_ns;
        raw_deg_ = sample->angle_deg;
        alpha_ = 0.0;
        intervals_ = 0;
        consistent_ = 0;
      } else {
        // The raw advance since the previous sample (the anchor may carry a filter correction).
        const double raw_advance_deg =
            have_speed_ ? predicted_deg + residual + wrap_half(anchor_deg_ - raw_deg_) : residual;
        const double omega_mid = raw_advance_deg / dt_s;  // = ω at the interval's midpoint
        if (intervals_ < 2) {
          // Bootstrap from differences: exact for constant acceleration after two intervals.
          alpha_ =
              intervals_ == 1 ? (omega_mid - prev_omega_mid_) / (0.5 * (dt_s + prev_dt_s_)) : 0.0;
          omega_ = omega_mid + 0.5 * alpha_ * dt_s;
          anchor_deg_ = sample->angle_deg;
        } else {
          // Critically damped g-h-k filter: propagate the constant-acceleration model, then
          // correct by the residual.
          const double omega_pred = omega_ + alpha_ * dt_s;
          anchor_deg_ = wrap_cycle(anchor_deg_ + predicted_deg + kGainAngle * residual);
          omega_ = omega_pred + kGainSpeed * residual / dt_s;
          alpha_ += kGainAccel * residual / (dt_s * dt_s);
        }
        have_speed_ = true;
        if (intervals_ == 0) {
          slip_filter_ = omega_mid;
        } else {
          const double beta = -std::expm1(-dt_s / slip_tau_s_);
          slip_filter_ += beta * (omega_mid - slip_filter_);
        }
        prev_omega_mid_ = omega_mid;
        prev_dt_s_ = dt_s;
        if (intervals_ < 2) ++intervals_;
        anchor_ns_ = sample->time_ns;
        raw_deg_ = sample->angle_deg;
        ++consistent_;
      }
    }
  }

  if (anchored_ && !lost_ && now_ns - anchor_ns_ > stale_ns_) {
    lost_ = true;
    ++counters_.losses;
  }
  // The slip test needs an encoder speed and a valid speed channel; without the latter the
  // previous verdict stands (an invalid speed channel is a guard condition of its own).
  if (anchored_ && !lost_ && intervals_ >= 1 && speed_ok) {
    const double ref = speed_rpm * kDegPerSPerRpm;
    const double scale = std::max(std::abs(ref), kMinSlipReference_deg_per_s);
    const bool slip = std::abs(slip_filter_ - ref) > slip_tol_ * scale;
    if (slip && !slipping_) ++counters_.slips;
    slipping_ = slip;
  }

  CrankEstimate e;
  e.residual_deg = residual;
  if (anchored_) {
    const double tau_s = static_cast<double>(now_ns - anchor_ns_) * kSecondsPerNs;
    e.angle_deg = wrap_cycle(anchor_deg_ + predict_advance_deg(tau_s));
    e.speed_deg_per_s = have_speed_ ? omega_ + alpha_ * tau_s : 0.0;
    e.accel_deg_per_s2 = alpha_;
  }
  const bool sample_failed = encoder_status == ChannelStatus::kNotFinite ||
                             encoder_status == ChannelStatus::kOutOfRange ||
                             encoder_status == ChannelStatus::kBadTimestamp ||
                             encoder_status == ChannelStatus::kRateExceeded;
  if (!anchored_) {
    e.status = TrackerStatus::kNoSignal;
  } else if (sample_failed) {
    e.status = TrackerStatus::kEncoderInvalid;
  } else if (lost_) {
    e.status = TrackerStatus::kLost;
  } else if (jumped) {
    e.status = TrackerStatus::kJump;
  } else if (slipping_) {
    e.status = TrackerStatus::kSlip;
  } else if (consistent_ < reacquire_) {
    e.status = TrackerStatus::kAcquiring;
  } else {
    e.status = sample != nullptr ? TrackerStatus::kTracking : TrackerStatus::kExtrapolating;
  }
  e.valid = e.status == TrackerStatus::kTracking || e.status == TrackerStatus::kExtrapolating;
  return e;
}

}  // namespace ringguard::rt
