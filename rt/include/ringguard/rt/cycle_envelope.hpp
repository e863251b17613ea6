// The envelope of a quantity over the last engine cycle (720° of crank), for the guard.
//
// Why. The ring's film quantities alternate stroke by stroke: a starved ring runs thin on
// every upstroke (it takes its supply from the bore film ahead of it) and thick on every
// downstroke (fed from below), so the instantaneous minimum film ratio or maximum asperity
// share crosses a threshold for at most one stroke — 20 ms at 1500 rpm, shorter than the
// guard's on-delays (20 … 200 ms). On the instantaneous value an on-delay longer than a
// stroke never elapses and a starving engine is never stopped. The guard therefore judges
// the worst value of the last cycle: the minimum film ratio and the maximum asperity share
// and wear rate over the last 720°, which stay beyond the threshold for as long as every
// cycle has a bad stroke. (The figure of merit of a ring pack is per cycle: the cycle's
// minimum film, dissertation §3.4–§3.6.)
//
// Start-up. The first cycle after a reset (the estimate's start or restart, while its film
// history and bore state settle) is passed through as it comes, not held: a start-up
// transient one stroke long must not outlast the on-delays (seen: the asperity share at 0.92
// for one stroke after the start held into a SHUTDOWN). The window starts after it.
//
// How. kBins crank bins of kBinDeg each hold the worst value seen during the bin's latest
// visit (a bin is restarted when the crank enters it, and bins skipped by a jump are
// restarted too, unless the crank stepped backwards); the envelope is the worst over the bins
// visited since the last reset (the other bins' worst is kept from the bin entry, so a step
// within a bin costs one comparison). NaN (estimate not valid) resets the envelope and is returned
// as NaN (the guard's invalid level); so is a non-finite angle. Resolution: the window is the last
// 720° to within one bin (10°). noexcept, no allocation: kBins doubles and flags.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

namespace ringguard::rt {

enum class Worst { kMin, kMax };

class CycleEnvelope {
 public:
  static constexpr std::size_t kBins = 72;
  static constexpr double kBinDeg = 720.0 / kBins;

  explicit CycleEnvelope(Worst worst) noexcept : worst_(worst) { reset(); }

  void reset() noexcept {
    visited_.fill(false);
    last_bin_ = kNone;
    have_others_ = false;
    entries_ = 0;
  }

  /// Adds the value at crank angle `crank_deg` (0 ≤ θ < 720) and returns the envelope.
  double update(double crank_deg, double value) noexcept {
    if (!std::isfinite(value) || !std::isfinite(crank_deg)) {
      reset();
      return std::numeric_limits<double>::quiet_NaN();
    }
    double a = std::fmod(crank_deg, 720.0);
    if (a < 0.0) a += 720.0;
    std::size_t bin = static_cast<std::size_t>(a / kBinDeg);
    if (bin >= kBins) bin = kBins - 1;
    // The first cycle after a reset (the estimate's start: its film history and bore state
    // are still settling) is judged as it comes, and not held: a start-up transient one
    // stroke long must not outlast the on-delays.
    if (entries_ <= kBins) {
      if (bin != last_bin_) ++entries_;
      if (entries_ <= kBins) {
        last_bin_ = bin;
        return value;
      }
      last_bin_ = kNone;  // the first held bin starts the window afresh
    }
    if (bin != last_bin_) {
      // Entering a bin restarts it; bins passed over since the last one (forward, as the
      // crank turns) are restarted with this value too.
      const std::size_t ahead = last_bin_ == kNone ? 0 : (bin + kBins - last_bin_) % kBins;
      if (ahead > 1 && ahead < kBins / 2) {  // not for a step backwards (encoder noise)
        for (std::size_t b = (last_bin_ + 1) % kBins; b != bin; b = (b + 1) % kBins) {
          value_[b] = value;
          visited_[b] = true;
        }
      }
      value_[bin] = value;
      visited_[bin] = true;
      last_bin_ = bin;
      // The other bins change only here: their worst is kept until the next bin.
      have_others_ = false;
      for (std::size_t b = 0; b < kBins; ++b) {
        if (b == bin || !visited_[b]) continue;
        others_ = have_others_ ? worse(others_, value_[b]) : value_[b];
        have_others_ = true;
      }
    } else {
      value_[bin] = worse(value_[bin], value);
    }
    return have_others_ ? worse(others_, value_[bin]) : value_[bin];
  }

 private:
  static constexpr std::size_t kNone = kBins;
  [[nodiscard]] double worse(double a, double b) const noexcept {
    return worst_ == Worst::kMin ? (b < a ? b : a) : (b > a ? b : a);
  }
  Worst worst_;
  std::array<double, kBins> value_{};
  std::array<bool, kBins> visited_{};
  std::size_t last_bin_{kNone};
  double others_{0.0};  // worst over the visited bins other than last_bin_ (have_others_)
  bool have_others_{false};
  std::size_t entries_{0};  // bins entered since the reset, up to kBins + 1 (warm-up)
};

}  // namespace ringguard::rt
