// Crank-angle tracker: the crank angle at every loop step from encoder samples that arrive
// at their own times, with its own validity (issue 7).
//
// Model. Between samples the crank turns with constant acceleration:
//   θ(t) = θ_k + ω_k·τ + ½·α·τ²,  τ = t − t_k,
// with (θ_k, ω_k, α) the state at the newest encoder sample t_k. The state comes from the
// encoder itself. A new track bootstraps from differences: the mean speed over an interval,
// Δθ/Δt, is the speed at the interval's midpoint when the acceleration is constant; two
// consecutive intervals give α = Δω_mid / Δt_mid and ω_k = ω_mid + α·Δt/2 — exact for
// constant speed after one interval and for constant acceleration after two. From then on a
// critically damped g-h-k (α-β-γ) filter with discount 0.9 (a memory of ≈ 10 samples)
// follows the samples: each residual r = θ_sample − θ_predicted corrects θ by g·r, ω by h·r/Δt
// and α by 2k·r/Δt², so one noisy sample moves the speed by a few per cent instead of r/Δt.
// On data that obey the model the residuals are zero and the bootstrap's exact state is
// kept. Before the encoder has given an interval, the speed channel's value is used (α = 0).
// Δθ is unwrapped against the prediction (the residual is taken in [−360°, 360°)), so any
// speed below one cycle per sample interval is followed.
//
// Faults, each making the tracker invalid:
//   - jump: a sample further than jump_tolerance_deg from the prediction (a missed reference
//     mark, lost teeth, a glitch). The tracker re-anchors on it, keeps its speed, drops the
//     acceleration and needs reacquire_samples consistent samples before it is valid again;
//   - slip: the raw encoder speed Δθ/Δt of each interval, filtered with slip_time_constant_s
//     (first order, exact discretisation β = 1 − exp(−Δt/τ)), differs from the speed channel by
//     more than slip_tolerance relative to the speed channel (min. 10 rpm) — the encoder's coupling
//     slips. Valid again once back within the tolerance;
//   - loss: no sample for more than stale_after_s. The next sample starts a new track
//     (anchor, then reacquire_samples consistent samples);
//   - the encoder channel itself invalid (its sample failed a check, inputs.hpp).
//
// update() is noexcept, allocates nothing, takes no lock.
#pragma once

#include <cstdint>

#include "ringguard/models/engine_config.hpp"
#include "ringguard/rt/inputs.hpp"

namespace ringguard::rt {

/// The tracker's state after an update. kTracking and kExtrapolating are valid.
enum class TrackerStatus : std::uint8_t {
  kTracking = 0,    ///< a consistent sample arrived this step
  kExtrapolating,   ///< no new sample; angle extrapolated within stale_after_s
  kNoSignal,        ///< no encoder sample yet
  kAcquiring,       ///< anchored, fewer than reacquire_samples consistent samples since
  kJump,            ///< this step's sample jumped off the prediction (re-anchored on it)
  kSlip,            ///< filtered encoder speed disagrees with the speed channel
  kLost,            ///< no sample for more than stale_after_s
  kEncoderInvalid,  ///< the encoder channel's newest sample failed its checks
};
[[nodiscard]] const char* tracker_status_name(TrackerStatus s) noexcept;

struct CrankEstimate {
  double angle_deg{0.0};         ///< 0 ≤ θ < 720 (deg); the extrapolation even when invalid
  double speed_deg_per_s{0.0};   ///< dθ/dt at this step (deg/s)
  double accel_deg_per_s2{0.0};  ///< α of the model (deg/s²)
  double residual_deg{0.0};      ///< newest sample − its prediction (deg); 0 without one
  TrackerStatus status{TrackerStatus::kNoSignal};
  bool valid{false};  ///< angle and speed usable by the estimator
  [[nodiscard]] double speed_rpm() const noexcept { return speed_deg_per_s / 6.0; }
};

struct TrackerCounters {
  std::uint64_t samples{0};  ///< encoder samples taken in
  std::uint64_t jumps{0};
  std::uint64_t slips{0};   ///< entries into kSlip
  std::uint64_t losses{0};  ///< entries into kLost
};

class CrankTracker {
 public:
  /// `cfg` must be validated (models::validate).
  explicit CrankTracker(const models::CrankInputConfig& cfg) noexcept;

  /// One loop step at `now_ns`. `sample`: this step's new accepted encoder sample or nullptr;
  /// `encoder_status`: the encoder channel's status from the InputReader; `speed_rpm` with
  /// `speed_valid`: the speed channel. Performs no heap allocation.
  CrankEstimate update(std::int64_t now_ns, const EncoderSample* sample,
                       ChannelStatus encoder_status, double speed_rpm, bool speed_valid) noexcept;

  [[nodiscard]] const TrackerCounters& counters() const noexcept { return counters_; }

 private:
  void start_track(const EncoderSample& s, double speed_rpm, bool speed_valid) noexcept;
  [[nodiscard]] double predict_advance_deg(double tau_s) const noexcept;

  double jump_tol_deg_;
  double slip_tol_;
  double slip_tau_s_;
  std::int64_t stale_ns_;
  int reacquire_;

  bool anchored_{false};
  double anchor_deg_{0.0};  // θ estimate at anchor_ns_ (deg)
  double raw_deg_{0.0};     // the newest raw sample's angle (deg)
  std::int64_t anchor_ns_{0};
  bool have_speed_{false};
  double omega_{0.0};  // deg/s at the anchor
  double alpha_{0.0};  // deg/s²
  int intervals_{0};   // encoder intervals since the track (re)started: 0, 1, 2 (= filtering)
  double prev_omega_mid_{0.0};
  double prev_dt_s_{0.0};
  double slip_filter_{0.0};  // filtered encoder speed (deg/s)
  bool slipping_{false};
  bool lost_{false};
  int consistent_{0};
  TrackerCounters counters_;
};

}  // namespace ringguard::rt
