// The guard: levels OK < WARN < ALARM < SHUTDOWN per monitored quantity, with on-delays,
// clearing deadbands, a latching SHUTDOWN and fail-safe handling of invalid inputs
// (issue 7; ARCHITECTURE.md "Guard"; limits: models::GuardConfig).
//
// Quantities. Seven measured/estimated ones (AnalogQuantity), each with a fixed direction:
//   film ratio h_min/σ alarms LOW; asperity share, wear rate, sapphire surface temperature,
//   through-wall ΔT, thermal stress ratio and heating rate alarm HIGH;
// one validity quantity per input channel (inputs.hpp Channel), and loop health.
//
// Rules for an analog quantity, per level L ∈ {WARN, ALARM, SHUTDOWN} that is enabled, on a
// valid value v at step time t (HIGH shown; LOW is the mirror image):
//   - condition: v > threshold_L. Level L becomes active at the first step at which the
//     condition has held at every step since t0 and t − t0 ≥ on_delay_L (t0 = the first step
//     of the run of steps with the condition). on_delay 0: active at the first such step.
//     A step without the condition before that resets the on-delay.
//   - clearing: an active level clears at the first step with v < threshold_L − deadband_L;
//     between that point and the threshold it stays active (hysteresis).
//   - the quantity's level is the highest active level; a SHUTDOWN that became active latches
//     (the level stays SHUTDOWN) until reset() releases it.
// An invalid value — NaN, ±∞, or outside the quantity's range (film ratio < 0, share outside
// [0, 1], wear rate < 0, temperature ≤ 0 K, ΔT, stress ratio or heating rate < 0) — makes
// every enabled level up to the quantity's invalid_level active at once (no on-delay): the
// level is at least invalid_level within the step, never lower. Those levels then clear
// only by the rule above, on valid values past their clearing points; levels above
// invalid_level keep their state and their on-delay is restarted.
// Input validity per channel: an invalid channel status (inputs.hpp is_invalid) sets the
// channel's quantity to guard.invalid_input_level at once; a valid, absent or off status
// clears it at once (unless it latched at SHUTDOWN). Loop health: the same with the loop
// statistics' escalation (loop_stats.hpp) and loop.overrun_level.
// Disabled quantities (the sapphire ones without a sapphire cylinder; channels whose mode is
// off) stay OK.
//
// Reset (an operator command): refused with kCausePersists while any latched quantity's
// SHUTDOWN cause persists — its SHUTDOWN level is still active without the latch (the value
// has not come back past the SHUTDOWN clearing point, the value is still invalid with
// invalid_level SHUTDOWN, the channel is still invalid, the loop still escalated) — and then
// nothing is released. Otherwise every latch is released and each quantity falls to the level
// its active levels give. kNothingLatched when there is no latch.
//
// Events. Every change of a quantity's level is a GuardEvent, pushed into the SPSC queue the
// guard was given (drained by a non-RT event log); a refused reset is an event too
// (from = to = SHUTDOWN). A full queue drops the event and counts it (events_dropped()),
// never blocks. Within a step, events come in quantity order (AnalogQuantity, then channels,
// then loop health).
//
// step() and reset() are noexcept, allocate nothing, take no lock, log nothing.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "ringguard/models/engine_config.hpp"
#include "ringguard/rt/inputs.hpp"
#include "ringguard/rt/spsc_queue.hpp"

namespace ringguard::rt {

using GuardLevel = models::GuardLevel;
[[nodiscard]] const char* guard_level_name(GuardLevel l) noexcept;

/// The analog quantities, in this order in GuardInputs::value.
enum class AnalogQuantity : std::uint8_t {
  kFilmRatio = 0,       ///< minimum h/σ over the ring nodes (dimensionless), alarms LOW;
                        ///< the loop gives the minimum over the last cycle (cycle_envelope.hpp)
  kAsperityShare,       ///< asperity load / total ring load (dimensionless), HIGH; the loop
                        ///< gives the maximum over the last cycle
  kWearRate,            ///< highest Archard wear depth rate on the bore (m/s), HIGH; the loop
                        ///< gives the maximum over the last cycle
  kSurfaceTemperature,  ///< highest sapphire surface temperature (K), HIGH
  kThroughWallDelta,    ///< largest through-wall |ΔT| (K), HIGH
  kStressRatio,         ///< thermal stress / allowed stress (dimensionless), HIGH
  kHeatingRate,         ///< highest surface |dT/dt| (K/s), HIGH
};
inline constexpr std::size_t kAnalogCount = 7;

/// Every guarded quantity: the analog ones, one per input channel, loop health.
inline constexpr std::size_t kQuantityCount = kAnalogCount + kChannelCount + 1;
/// Index of a quantity in Guard::level() and GuardEvent::quantity.
[[nodiscard]] constexpr std::size_t quantity_index(AnalogQuantity q) noexcept {
  return static_cast<std::size_t>(q);
}
[[nodiscard]] constexpr std::size_t quantity_index(Channel c) noexcept {
  return kAnalogCount + static_cast<std::size_t>(c);
}
inline constexpr std::size_t kLoopHealthIndex = kAnalogCount + kChannelCount;
/// GuardInputs::bus_state from which loop health is raised (error-passive).
inline constexpr std::uint8_t kBusFaultState = 2;
/// "film_ratio", …, "input.crank_angle", …, "loop_health".
[[nodiscard]] const char* quantity_name(std::size_t index) noexcept;

/// Why a quantity's level changed.
enum class GuardReason : std::uint8_t {
  kExceeded = 0,   ///< value beyond the new level's threshold for its on-delay
  kCleared,        ///< value back past the old level's clearing point (threshold ∓ deadband)
  kInvalidValue,   ///< value NaN, infinite or outside the quantity's range → fail-safe level
  kInputInvalid,   ///< input channel invalid (detail = its ChannelStatus)
  kInputRestored,  ///< input channel valid, absent or off again
  kLoopOverruns,   ///< loop statistics escalated
  kLoopRecovered,  ///< loop statistics no longer escalated
  kReset,          ///< a latched SHUTDOWN released by reset()
  kResetRefused,   ///< reset() refused: this quantity's SHUTDOWN cause persists
  kBusFault,       ///< loop health: the guard's CAN controller error-passive or bus-off
                   ///< (detail: bus::ControllerState, 2 passive, 3 bus-off)
};
[[nodiscard]] const char* guard_reason_name(GuardReason r) noexcept;

struct GuardEvent {
  std::int64_t time_ns{0};    ///< step time (ns)
  double crank_deg{0.0};      ///< crank angle at the step (deg; as the loop passed it)
  std::uint32_t sequence{0};  ///< 1, 2, … per event made (dropped ones included)
  std::uint8_t quantity{0};   ///< quantity index (quantity_name)
  GuardLevel from{GuardLevel::kOk};
  GuardLevel to{GuardLevel::kOk};
  GuardReason reason{GuardReason::kExceeded};
  std::uint8_t detail{0};  ///< kInputInvalid: the ChannelStatus; otherwise 0
  /// The value that caused it (the quantity's unit; 1/0 = invalid/valid for channels and
  /// loop health; NaN when the value itself was NaN).
  double value{0.0};
  /// Raising: the new level's threshold; clearing: the old level's clearing point; NaN for
  /// fail-safe, channel, loop and reset events.
  double threshold{0.0};
};

/// What the guard sees at one step.
struct GuardInputs {
  /// Per AnalogQuantity (its unit); NaN when the producer has no valid value.
  std::array<double, kAnalogCount> value{};
  /// Per Channel, from the InputReader (the loop sets kTrackerInvalid on the crank angle
  /// when the tracker is invalid).
  std::array<ChannelStatus, kChannelCount> channel{};
  bool loop_escalated{false};  ///< LoopStats::escalated()
  /// The guard's CAN controller (InputMailbox::bus_state(): 0 error active, 1 warning,
  /// 2 error-passive, 3 bus-off); ≥ 2 raises loop health like escalated statistics.
  std::uint8_t bus_state{0};

  [[nodiscard]] double& at(AnalogQuantity q) noexcept { return value[quantity_index(q)]; }
};

enum class ResetStatus : std::uint8_t {
  kAccepted = 0,    ///< every latch released
  kNothingLatched,  ///< no quantity was latched; nothing changed
  kCausePersists,   ///< refused: `quantity` still has its SHUTDOWN cause; nothing changed
};

struct ResetResult {
  ResetStatus status{ResetStatus::kNothingLatched};
  std::size_t quantity{0};  ///< kCausePersists: the first quantity whose cause persists
};

class Guard {
 public:
  /// `cfg` must be validated (models::validate). The sapphire quantities are monitored only
  /// when cfg.sapphire.enabled; a channel only when its mode is not off. Events go into
  /// `events` (owned by the caller, outlives the guard).
  Guard(const models::EngineConfig& cfg, SpscQueue<GuardEvent>& events) noexcept;

  /// One step at time `time_ns` (non-decreasing from step to step), crank angle for the
  /// events. Returns the overall level (the highest of all quantities). Performs no heap
  /// allocation, takes no lock.
  GuardLevel step(const GuardInputs& in, std::int64_t time_ns, double crank_deg) noexcept;

  /// Releases the latched SHUTDOWN levels unless a cause persists (see the file comment).
  ResetResult reset(std::int64_t time_ns, double crank_deg) noexcept;

  [[nodiscard]] GuardLevel level() const noexcept { return overall_; }
  [[nodiscard]] GuardLevel level(std::size_t quantity) const noexcept { return q_[quantity].level; }
  [[nodiscard]] bool latched(std::size_t quantity) const noexcept { return q_[quantity].latched; }
  [[nodiscard]] bool any_latched() const noexcept;
  [[nodiscard]] std::uint64_t events_dropped() const noexcept { return dropped_; }
  [[nodiscard]] std::uint32_t events_made() const noexcept { return sequence_; }

 private:
  static constexpr std::size_t kLevels = 3;  // WARN, ALARM, SHUTDOWN
  struct Limit {
    bool enabled{false};
    double threshold{0.0};
    std::int64_t on_delay_ns{0};
    double clear_point{0.0};  // threshold ∓ deadband
  };
  struct Quantity {
    bool monitored{false};
    bool high{true};
    bool discrete{false};  // channel or loop health: bad/good, no thresholds
    double lo{0.0};        // valid range of the value
    double hi{0.0};
    std::array<Limit, kLevels> limit{};
    GuardLevel fail_level{GuardLevel::kAlarm};  // invalid value / bad discrete state
    // State.
    std::array<bool, kLevels> active{};
    std::array<bool, kLevels> pending{};
    std::array<std::int64_t, kLevels> pending_since_ns{};
    bool latched{false};
    GuardLevel level{GuardLevel::kOk};
  };

  void step_analog(std::size_t i, double v, std::int64_t t, double crank) noexcept;
  void step_discrete(std::size_t i, bool bad, std::uint8_t detail, std::int64_t t,
                     double crank) noexcept;
  [[nodiscard]] static GuardLevel unlatched_level(const Quantity& q) noexcept;
  void emit(std::int64_t t, double crank, std::size_t i, GuardLevel from, GuardLevel to,
            GuardReason reason, std::uint8_t detail, double value, double threshold) noexcept;

  std::array<Quantity, kQuantityCount> q_{};
  GuardLevel overall_{GuardLevel::kOk};
  SpscQueue<GuardEvent>* events_;
  std::uint64_t dropped_{0};
  std::uint32_t sequence_{0};
};

}  // namespace ringguard::rt
