// Loop statistics: wake-up latency and compute-time histograms, overruns and the overrun
// policy (issue 7; models::LoopConfig states the policies).
//
// Per step the loop hands over three times on its clock: the deadline it slept to, when it
// woke, and when the step's work ended. Wake-up latency = wake − deadline, compute time =
// end − wake. A step overruns when it ends after the next deadline (end > deadline + period).
// What happens next is the policy's:
//   kSkip      next deadline = the first grid deadline (deadline + k·period) after `end`; the
//              deadlines in between are skipped and counted;
//   kCount     next deadline = deadline + period (the grid is kept; late steps run back to back);
//   kEscalate  as kSkip, and while at least overrun_escalate_count of the last
//              overrun_window_steps steps overran, the loop health is escalated (the guard
//              raises its loop-health quantity to overrun_level).
//
// Histograms have fixed bins of one width, the last bin collecting everything beyond; a
// percentile is the upper edge of the bin that holds the ⌈p·n⌉-th smallest sample (a
// conservative bound), or the largest sample when that falls in the overflow bin.
// Storage is allocated in the constructors; record_step() and the histogram's record() are
// noexcept, allocate nothing and take no lock.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "ringguard/models/engine_config.hpp"

namespace ringguard::rt {

class Histogram {
 public:
  /// `bins` bins of `bin_width_ns` (both ≥ 1; smaller values are raised to 1): bin i holds
  /// [i·w, (i+1)·w), the last one everything from (bins − 1)·w up; negative samples go to
  /// bin 0. Setup time (allocates).
  Histogram(std::int64_t bin_width_ns, std::size_t bins);

  void record(std::int64_t value_ns) noexcept;
  void clear() noexcept;

  [[nodiscard]] std::uint64_t count() const noexcept { return count_; }
  [[nodiscard]] std::int64_t min_ns() const noexcept { return count_ == 0 ? 0 : min_; }
  [[nodiscard]] std::int64_t max_ns() const noexcept { return count_ == 0 ? 0 : max_; }
  /// Mean of the samples (ns); 0 without samples.
  [[nodiscard]] double mean_ns() const noexcept;
  /// The p-quantile bound, 0 ≤ p ≤ 1 (clamped; NaN → 0): upper edge of the bin holding the
  /// ⌈p·n⌉-th smallest sample (the first sample for p = 0), max_ns() in the overflow bin.
  /// 0 without samples.
  [[nodiscard]] std::int64_t percentile_ns(double p) const noexcept;
  [[nodiscard]] std::int64_t bin_width_ns() const noexcept { return width_; }
  [[nodiscard]] const std::vector<std::uint64_t>& bins() const noexcept { return bins_; }

 private:
  std::int64_t width_;
  std::vector<std::uint64_t> bins_;
  std::uint64_t count_{0};
  std::int64_t min_{0};
  std::int64_t max_{0};
  double sum_{0.0};
};

/// The verdict on one step.
struct StepVerdict {
  bool overrun{false};               ///< the step ended after the next deadline
  std::int64_t skipped_periods{0};   ///< deadlines skipped (kSkip, kEscalate), 0 otherwise
  std::int64_t next_deadline_ns{0};  ///< where the loop sleeps to next
  bool escalated{false};             ///< loop health escalated now (kEscalate only)
  bool escalation_changed{false};    ///< `escalated` differs from the step before
};

struct LoopCounters {
  std::uint64_t steps{0};
  std::uint64_t overruns{0};
  std::uint64_t skipped_periods{0};
  std::uint64_t escalations{0};         ///< entries into the escalated state
  std::uint64_t overruns_in_window{0};  ///< among the last overrun_window_steps steps
};

class LoopStats {
 public:
  /// `cfg` must be validated (models::validate). Setup time (allocates the histograms and
  /// the window).
  explicit LoopStats(const models::LoopConfig& cfg);

  /// One step: `deadline_ns` it slept to, `wake_ns` it woke, `end_ns` its work ended.
  /// Performs no heap allocation.
  StepVerdict record_step(std::int64_t deadline_ns, std::int64_t wake_ns,
                          std::int64_t end_ns) noexcept;

  [[nodiscard]] const Histogram& wake_latency() const noexcept { return latency_; }
  [[nodiscard]] const Histogram& compute_time() const noexcept { return compute_; }
  [[nodiscard]] const LoopCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] bool escalated() const noexcept { return escalated_; }
  [[nodiscard]] std::int64_t period_ns() const noexcept { return period_ns_; }

 private:
  std::int64_t period_ns_;
  models::OverrunPolicy policy_;
  std::uint64_t escalate_count_;
  Histogram latency_;
  Histogram compute_;
  std::vector<std::uint8_t> window_;  // 1 = that step overran; ring over the last M steps
  std::size_t window_pos_{0};
  bool escalated_{false};
  LoopCounters counters_;
};

}  // namespace ringguard::rt
