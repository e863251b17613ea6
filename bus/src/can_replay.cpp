#include "ringguard/bus/can_replay.hpp"

#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>

namespace ringguard::bus {

namespace {
constexpr std::int64_t kNsPerS = 1'000'000'000;

timespec to_timespec(std::int64_t ns) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(ns % kNsPerS);
  if (ts.tv_nsec < 0) {
    ts.tv_nsec += kNsPerS;
    --ts.tv_sec;
  }
  return ts;
}
}  // namespace

std::int64_t MonotonicClock::now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

void MonotonicClock::sleep_until(std::int64_t deadline_ns) noexcept {
  const timespec ts = to_timespec(deadline_ns);
  // Absolute: a signal that interrupts the sleep resumes it toward the same deadline.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

void SimulatedClock::sleep_until(std::int64_t deadline_ns) noexcept {
  now_ = std::max(now_, deadline_ns);
  if (hook_ != nullptr) hook_(context_, now_);
}

ReplayResult CanReplayer::replay(std::span<const LogRecord> records, const ReplayOptions& options,
                                 ReplayFrameHook hook, void* context) noexcept {
  ReplayResult r;
  if (!(options.speed > 0.0) || !std::isfinite(options.speed)) {
    r.bad_options = true;
    return r;
  }
  r.start_ns = clock_->now_ns() + options.start_delay_ns;
  if (records.empty()) return r;
  const std::int64_t log_t0 = records.front().time_ns;
  bool any_sent = false;
  for (std::size_t i = 0; i < records.size(); ++i) {
    const LogRecord& rec = records[i];
    if ((rec.frame.error() && !options.send_error_frames) ||
        (!options.only_interface.empty() && rec.interface_name() != options.only_interface)) {
      ++r.skipped;
      continue;
    }
    // Offsets from the first record, scaled; exact integer arithmetic at speed 1.
    const std::int64_t offset = rec.time_ns - log_t0;
    const std::int64_t scaled =
        options.speed == 1.0
            ? offset
            : static_cast<std::int64_t>(std::llround(static_cast<double>(offset) / options.speed));
    const std::int64_t deadline = r.start_ns + scaled;
    clock_->sleep_until(deadline);
    ReplayEvent e;
    e.index = i;
    e.deadline_ns = deadline;
    e.sent_ns = clock_->now_ns();
    e.status = transport_->send(rec.frame);
    if (e.status == TxStatus::kOk) {
      ++r.sent;
      const std::int64_t late = e.sent_ns - deadline;
      r.max_lateness_ns = any_sent ? std::max(r.max_lateness_ns, late) : late;
      any_sent = true;
    } else {
      ++r.failed;
    }
    if (hook != nullptr) hook(context, e);
  }
  return r;
}

}  // namespace ringguard::bus
