// Loop statistics (loop_stats.hpp states the rules).
#include "ringguard/rt/loop_stats.hpp"

#include <algorithm>
#include <cmath>

namespace ringguard::rt {

namespace {
std::int64_t to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }
}  // namespace

Histogram::Histogram(std::int64_t bin_width_ns, std::size_t bins)
    : width_(std::max<std::int64_t>(bin_width_ns, 1)), bins_(std::max<std::size_t>(bins, 1), 0) {}

void Histogram::record(std::int64_t value_ns) noexcept {
  const std::size_t last = bins_.size() - 1;
  const std::int64_t b = value_ns < 0 ? 0 : value_ns / width_;
  const std::size_t i = static_cast<std::uint64_t>(b) >= last ? last : static_cast<std::size_t>(b);
  ++bins_[i];
  if (count_ == 0) {
    min_ = value_ns;
    max_ = value_ns;
  } else {
    min_ = std::min(min_, value_ns);
    max_ = std::max(max_, value_ns);
  }
  ++count_;
  sum_ += static_cast<double>(value_ns);
}

void Histogram::clear() noexcept {
  std::fill(bins_.begin(), bins_.end(), 0);
  count_ = 0;
  min_ = 0;
  max_ = 0;
  sum_ = 0.0;
}

double Histogram::mean_ns() const noexcept {
  return count_ == 0 ? 0.0 : sum_ / static_cast<double>(count_);
}

std::int64_t Histogram::percentile_ns(double p) const noexcept {
  if (count_ == 0) return 0;
  const double q = std::isnan(p) ? 0.0 : std::clamp(p, 0.0, 1.0);
  // Rank of the sample sought, 1 … n.
  auto rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_)));
  rank = std::clamp<std::uint64_t>(rank, 1, count_);
  std::uint64_t seen = 0;
  const std::size_t last = bins_.size() - 1;
  for (std::size_t i = 0; i < bins_.size(); ++i) {
    seen += bins_[i];
    if (seen >= rank) {
      if (i == last) return max_;
      return static_cast<std::int64_t>(i + 1) * width_;
    }
  }
  return max_;
}

LoopStats::LoopStats(const models::LoopConfig& cfg)
    : period_ns_(std::max<std::int64_t>(to_ns(cfg.step_period_s), 1)),
      policy_(cfg.overrun_policy),
      escalate_count_(static_cast<std::uint64_t>(std::max(cfg.overrun_escalate_count, 1))),
      latency_(to_ns(cfg.histogram_bin_s), static_cast<std::size_t>(cfg.histogram_bins)),
      compute_(to_ns(cfg.histogram_bin_s), static_cast<std::size_t>(cfg.histogram_bins)),
      window_(static_cast<std::size_t>(std::max(cfg.overrun_window_steps, 1)), 0) {}

StepVerdict LoopStats::record_step(std::int64_t deadline_ns, std::int64_t wake_ns,
                                   std::int64_t end_ns) noexcept {
  StepVerdict v;
  latency_.record(wake_ns - deadline_ns);
  compute_.record(end_ns - wake_ns);
  ++counters_.steps;
  const std::int64_t next = deadline_ns + period_ns_;
  v.overrun = end_ns > next;
  v.next_deadline_ns = next;
  if (v.overrun) {
    ++counters_.overruns;
    if (policy_ != models::OverrunPolicy::kCount) {
      // The first grid deadline after end: deadline + k·period, k = ⌊(end − deadline)/period⌋ + 1.
      const std::int64_t k = (end_ns - deadline_ns) / period_ns_ + 1;
      v.next_deadline_ns = deadline_ns + k * period_ns_;
      v.skipped_periods = k - 1;
      counters_.skipped_periods += static_cast<std::uint64_t>(v.skipped_periods);
    }
  }
  // The window of the last M steps: drop the oldest, add this one.
  std::uint8_t& slot = window_[window_pos_];
  counters_.overruns_in_window -= slot;
  slot = v.overrun ? 1 : 0;
  counters_.overruns_in_window += slot;
  window_pos_ = window_pos_ + 1 == window_.size() ? 0 : window_pos_ + 1;

  const bool was = escalated_;
  escalated_ = policy_ == models::OverrunPolicy::kEscalate &&
               counters_.overruns_in_window >= escalate_count_;
  if (escalated_ && !was) ++counters_.escalations;
  v.escalated = escalated_;
  v.escalation_changed = escalated_ != was;
  return v;
}

}  // namespace ringguard::rt
