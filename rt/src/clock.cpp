// The wall clock (CLOCK_MONOTONIC, absolute clock_nanosleep) and the simulated clock.
#include "ringguard/rt/clock.hpp"

#include <cerrno>
#include <ctime>

namespace ringguard::rt {

namespace {
constexpr std::int64_t kNsPerS = 1'000'000'000;
}  // namespace

std::int64_t WallClock::now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

SleepStatus WallClock::sleep_until(std::int64_t deadline_ns) noexcept {
  if (deadline_ns <= now_ns()) return SleepStatus::kDeadlinePassed;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(deadline_ns % kNsPerS);
  while (true) {
    // clock_nanosleep returns the error number instead of setting errno.
    const int rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    if (rc == 0) return SleepStatus::kSlept;
    if (rc != EINTR) return SleepStatus::kError;
  }
}

SleepStatus SimulatedClock::sleep_until(std::int64_t deadline_ns) noexcept {
  if (deadline_ns <= now_) return SleepStatus::kDeadlinePassed;
  now_ = deadline_ns + wake_latency_;
  ++sleeps_;
  return SleepStatus::kSlept;
}

void SimulatedClock::advance(std::int64_t dt_ns) noexcept {
  if (dt_ns > 0) now_ += dt_ns;
}

void SimulatedClock::set_wake_latency(std::int64_t latency_ns) noexcept {
  wake_latency_ = latency_ns > 0 ? latency_ns : 0;
}

}  // namespace ringguard::rt
