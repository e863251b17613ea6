// Replays candump log records onto a CanTransport with the log's timing.
//
// Pacing: frame i is due at the absolute time deadline_i = t0 + (t_i − t_0)/speed, where t_i
// is its log timestamp, t_0 the first record's and t0 = clock.now_ns() at the start plus
// start_delay_ns. The replayer sleeps to each deadline with an absolute sleep
// (MonotonicClock: clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME)), so a late frame (a slow
// send, a preempted thread) does not shift the ones after it: lateness never accumulates.
// Records go out in file order; a timestamp earlier than the one before (a merged log) is
// sent at once (its deadline has passed).
//
// SimulatedClock runs the same code in simulated time: sleep_until() advances its time to
// the deadline at once (never backwards) and calls an optional hook, so a test can step the
// receiving side; every frame's send time equals its deadline exactly.
//
// Error frames in the log are skipped unless send_error_frames (on vcan a raw socket can
// send them; on real hardware the controller makes them). replay() is noexcept and
// allocation-free; it sends with CanTransport::send() and reports every frame to an optional
// per-frame hook.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "ringguard/bus/can_transport.hpp"
#include "ringguard/bus/candump_log.hpp"

namespace ringguard::bus {

/// The replayer's time: a monotonic clock and an absolute sleep on it.
class ReplayClock {
 public:
  virtual ~ReplayClock() = default;
  [[nodiscard]] virtual std::int64_t now_ns() noexcept = 0;
  /// Returns at (or after) the absolute time `deadline_ns`; at once when it has passed.
  virtual void sleep_until(std::int64_t deadline_ns) noexcept = 0;
};

/// CLOCK_MONOTONIC; sleep_until() is clock_nanosleep(TIMER_ABSTIME), resumed after EINTR.
class MonotonicClock final : public ReplayClock {
 public:
  [[nodiscard]] std::int64_t now_ns() noexcept override;
  void sleep_until(std::int64_t deadline_ns) noexcept override;
};

/// Simulated time (ns): sleeping moves the time forward to the deadline at once.
class SimulatedClock final : public ReplayClock {
 public:
  /// Called after each advance with the new time (plain function pointer: no allocation).
  using AdvanceHook = void (*)(void* context, std::int64_t now_ns) noexcept;

  explicit SimulatedClock(std::int64_t start_ns = 0) noexcept : now_(start_ns) {}
  [[nodiscard]] std::int64_t now_ns() noexcept override { return now_; }
  void sleep_until(std::int64_t deadline_ns) noexcept override;
  void set_hook(AdvanceHook hook, void* context) noexcept {
    hook_ = hook;
    context_ = context;
  }
  void advance_to(std::int64_t t) noexcept { sleep_until(t); }

 private:
  std::int64_t now_;
  AdvanceHook hook_{nullptr};
  void* context_{nullptr};
};

struct ReplayOptions {
  double speed{1.0};                ///< > 0; 2 replays twice as fast
  std::int64_t start_delay_ns{0};   ///< t0 = now + this
  bool send_error_frames{false};    ///< else error frames are skipped (counted)
  std::string_view only_interface;  ///< non-empty: replay only records of this interface
};

/// One replayed record, for the per-frame hook.
struct ReplayEvent {
  std::size_t index{0};         ///< in the record span
  std::int64_t deadline_ns{0};  ///< when it was due (replay clock)
  std::int64_t sent_ns{0};      ///< clock time just before send()
  TxStatus status{TxStatus::kOk};
};
using ReplayFrameHook = void (*)(void* context, const ReplayEvent& e) noexcept;

struct ReplayResult {
  std::size_t sent{0};              ///< send() kOk
  std::size_t failed{0};            ///< send() anything else
  std::size_t skipped{0};           ///< error frames (unless sent) and other interfaces
  std::int64_t start_ns{0};         ///< t0
  std::int64_t max_lateness_ns{0};  ///< max over sent frames of sent_ns − deadline_ns
  bool bad_options{false};          ///< speed ≤ 0 or not finite: nothing replayed
};

class CanReplayer {
 public:
  CanReplayer(CanTransport& transport, ReplayClock& clock) noexcept
      : transport_(&transport), clock_(&clock) {}

  ReplayResult replay(std::span<const LogRecord> records, const ReplayOptions& options = {},
                      ReplayFrameHook hook = nullptr, void* context = nullptr) noexcept;

 private:
  CanTransport* transport_;
  ReplayClock* clock_;
};

}  // namespace ringguard::bus
