// The clock seam (ARCHITECTURE.md "The real-time loop"): the loop reads time and sleeps to
// absolute deadlines only through this interface, so that the same loop runs on the wall
// clock in the daemon and step-locked on simulated time in replay and tests.
//
// All times are int64 nanoseconds on one monotonic time line (CLOCK_MONOTONIC for the wall
// clock; an arbitrary origin, 0 by default, for the simulated one). now_ns() and
// sleep_until() are noexcept, allocate nothing and take no lock.
#pragma once

#include <cstdint>

namespace ringguard::rt {

/// What sleep_until() did.
enum class SleepStatus : std::uint8_t {
  kSlept = 0,       ///< slept until the deadline (or the simulated clock moved to it)
  kDeadlinePassed,  ///< the deadline was already past at the call: returned at once
  kError,           ///< the OS refused the sleep (wall clock only; not EINTR, which is retried)
};

class Clock {
 public:
  virtual ~Clock() = default;
  Clock() = default;
  Clock(const Clock&) = delete;
  Clock& operator=(const Clock&) = delete;

  /// The current time (ns).
  [[nodiscard]] virtual std::int64_t now_ns() noexcept = 0;
  /// Returns at or after `deadline_ns` (absolute). A deadline in the past returns at once.
  virtual SleepStatus sleep_until(std::int64_t deadline_ns) noexcept = 0;
};

/// CLOCK_MONOTONIC with absolute clock_nanosleep (TIMER_ABSTIME): no drift from relative
/// sleeps, and an interrupted sleep (EINTR) is resumed to the same deadline.
class WallClock final : public Clock {
 public:
  [[nodiscard]] std::int64_t now_ns() noexcept override;
  SleepStatus sleep_until(std::int64_t deadline_ns) noexcept override;
};

/// Simulated time, step-locked: time stands still except when the loop sleeps (the clock
/// jumps to the deadline, plus the configured wake-up latency) or the test advances it (e.g.
/// to model a step's compute time or an injected slow step). Deterministic: no OS call.
class SimulatedClock final : public Clock {
 public:
  explicit SimulatedClock(std::int64_t start_ns = 0) noexcept : now_(start_ns) {}

  [[nodiscard]] std::int64_t now_ns() noexcept override { return now_; }
  /// Deadline ahead: time becomes deadline + wake latency, kSlept. Deadline at or behind the
  /// current time: time unchanged, kDeadlinePassed (as the wall clock returns at once).
  SleepStatus sleep_until(std::int64_t deadline_ns) noexcept override;

  /// Moves time forward by `dt_ns` (negative values are ignored: time never runs back).
  void advance(std::int64_t dt_ns) noexcept;
  /// Wake-up latency added to every later sleep that reaches its deadline (≥ 0; negative → 0).
  void set_wake_latency(std::int64_t latency_ns) noexcept;
  /// Sleeps that reached a deadline (kSlept) so far.
  [[nodiscard]] std::uint64_t sleeps() const noexcept { return sleeps_; }

 private:
  std::int64_t now_;
  std::int64_t wake_latency_{0};
  std::uint64_t sleeps_{0};
};

}  // namespace ringguard::rt
