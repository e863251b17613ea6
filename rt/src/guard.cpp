// The guard's state machine (guard.hpp states every rule).
#include "ringguard/rt/guard.hpp"

#include <cmath>
#include <limits>

namespace ringguard::rt {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kShutdownSlot = 2;  // index of SHUTDOWN in the per-level arrays

// Level of slot l (0 = WARN, 1 = ALARM, 2 = SHUTDOWN).
constexpr GuardLevel level_of_slot(std::size_t l) noexcept {
  return static_cast<GuardLevel>(static_cast<std::uint8_t>(l + 1));
}
constexpr std::size_t slot_of(GuardLevel l) noexcept {
  return static_cast<std::size_t>(static_cast<std::uint8_t>(l)) - 1;
}

std::int64_t to_ns(double s) noexcept { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

}  // namespace

const char* guard_level_name(GuardLevel l) noexcept {
  switch (l) {
    case GuardLevel::kOk:
      return "OK";
    case GuardLevel::kWarn:
      return "WARN";
    case GuardLevel::kAlarm:
      return "ALARM";
    case GuardLevel::kShutdown:
      return "SHUTDOWN";
  }
  return "?";
}

const char* quantity_name(std::size_t index) noexcept {
  static constexpr std::array<const char*, kAnalogCount> kAnalog{
      "film_ratio",         "asperity_share", "wear_rate",   "surface_temperature",
      "through_wall_delta", "stress_ratio",   "heating_rate"};
  static constexpr std::array<const char*, kChannelCount> kInputs{
      "input.crank_angle",         "input.speed",
      "input.cylinder_pressure",   "input.oil_temperature",
      "input.coolant_temperature", "input.ir_zones",
      "input.supplied_film"};
  if (index < kAnalogCount) return kAnalog[index];
  if (index < kLoopHealthIndex) return kInputs[index - kAnalogCount];
  if (index == kLoopHealthIndex) return "loop_health";
  return "?";
}

const char* guard_reason_name(GuardReason r) noexcept {
  switch (r) {
    case GuardReason::kExceeded:
      return "exceeded";
    case GuardReason::kCleared:
      return "cleared";
    case GuardReason::kInvalidValue:
      return "invalid_value";
    case GuardReason::kInputInvalid:
      return "input_invalid";
    case GuardReason::kInputRestored:
      return "input_restored";
    case GuardReason::kLoopOverruns:
      return "loop_overruns";
    case GuardReason::kBusFault:
      return "bus_fault";
    case GuardReason::kLoopRecovered:
      return "loop_recovered";
    case GuardReason::kReset:
      return "reset";
    case GuardReason::kResetRefused:
      return "reset_refused";
  }
  return "?";
}

Guard::Guard(const models::EngineConfig& cfg, SpscQueue<GuardEvent>& events) noexcept
    : events_(&events) {
  const auto& g = cfg.guard;
  const bool sapphire = cfg.sapphire.enabled;
  // Ranges of valid values: outside them a value is invalid (not merely alarming).
  const double tiny = std::numeric_limits<double>::min();  // a temperature must be > 0 K
  struct Def {
    AnalogQuantity q;
    const models::GuardQuantityConfig* c;
    bool monitored;
    bool high;
    double lo;
    double hi;
  };
  const std::array<Def, kAnalogCount> defs{{
      {AnalogQuantity::kFilmRatio, &g.film_ratio, true, false, 0.0, kInf},
      {AnalogQuantity::kAsperityShare, &g.asperity_share, true, true, 0.0, 1.0},
      {AnalogQuantity::kWearRate, &g.wear_rate, true, true, 0.0, kInf},
      {AnalogQuantity::kSurfaceTemperature, &g.surface_temperature, sapphire, true, tiny, kInf},
      {AnalogQuantity::kThroughWallDelta, &g.through_wall_delta, sapphire, true, 0.0, kInf},
      {AnalogQuantity::kStressRatio, &g.stress_ratio, sapphire, true, 0.0, kInf},
      {AnalogQuantity::kHeatingRate, &g.heating_rate, sapphire, true, 0.0, kInf},
  }};
  for (const Def& d : defs) {
    Quantity& q = q_[quantity_index(d.q)];
    q.monitored = d.monitored;
    q.high = d.high;
    q.lo = d.lo;
    q.hi = d.hi;
    q.fail_level = d.c->invalid_level;
    const std::array<const models::GuardLimit*, kLevels> lims{&d.c->warn, &d.c->alarm,
                                                              &d.c->shutdown};
    for (std::size_t l = 0; l < kLevels; ++l) {
      const models::GuardLimit& m = *lims[l];
      q.limit[l] = {m.enabled, m.threshold, to_ns(m.on_delay_s),
                    d.high ? m.threshold - m.deadband : m.threshold + m.deadband};
    }
  }
  const auto mode_of = [&cfg](Channel c) {
    switch (c) {
      case Channel::kCrankAngle:
        return models::InputMode::kRequired;
      case Channel::kSpeed:
        return cfg.inputs.speed.mode;
      case Channel::kCylinderPressure:
        return cfg.inputs.cylinder_pressure.mode;
      case Channel::kOilTemperature:
        return cfg.inputs.oil_temperature.mode;
      case Channel::kCoolantTemperature:
        return cfg.inputs.coolant_temperature.mode;
      case Channel::kIrZones:
        return cfg.sapphire.enabled ? cfg.inputs.ir_zones.mode : models::InputMode::kOff;
      case Channel::kSuppliedFilm:
        return cfg.inputs.supplied_film.mode;
    }
    return models::InputMode::kOff;
  };
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    Quantity& q = q_[kAnalogCount + c];
    q.discrete = true;
    q.monitored = mode_of(static_cast<Channel>(c)) != models::InputMode::kOff;
    q.fail_level = g.invalid_input_level;
  }
  Quantity& loop = q_[kLoopHealthIndex];
  loop.discrete = true;
  // Always watched: escalated statistics (only with overrun_policy "escalate") and the CAN
  // controller's error-passive / bus-off both raise it.
  loop.monitored = true;
  loop.fail_level = cfg.loop.overrun_level;
}

GuardLevel Guard::unlatched_level(const Quantity& q) noexcept {
  for (std::size_t l = kLevels; l-- > 0;) {
    if (q.active[l]) return level_of_slot(l);
  }
  return GuardLevel::kOk;
}

bool Guard::any_latched() const noexcept {
  for (const Quantity& q : q_) {
    if (q.latched) return true;
  }
  return false;
}

void Guard::emit(std::int64_t t, double crank, std::size_t i, GuardLevel from, GuardLevel to,
                 GuardReason reason, std::uint8_t detail, double value, double threshold) noexcept {
  GuardEvent e;
  e.time_ns = t;
  e.crank_deg = crank;
  e.sequence = ++sequence_;
  e.quantity = static_cast<std::uint8_t>(i);
  e.from = from;
  e.to = to;
  e.reason = reason;
  e.detail = detail;
  e.value = value;
  e.threshold = threshold;
  if (!events_->try_push(e)) ++dropped_;
}

void Guard::step_analog(std::size_t i, double v, std::int64_t t, double crank) noexcept {
  Quantity& q = q_[i];
  const GuardLevel before = q.level;
  const bool invalid = !std::isfinite(v) || v < q.lo || v > q.hi;
  if (invalid) {
    // Fail-safe: every level up to fail_level at once, enabled or not; the on-delays of the
    // levels above restart (their condition cannot be judged).
    for (std::size_t l = 0; l < kLevels; ++l) {
      if (level_of_slot(l) <= q.fail_level) q.active[l] = true;
      q.pending[l] = false;
    }
  } else {
    for (std::size_t l = 0; l < kLevels; ++l) {
      const Limit& lim = q.limit[l];
      if (!lim.enabled) {
        q.active[l] = false;  // only a fail-safe can set it; a valid value clears it
        q.pending[l] = false;
        continue;
      }
      const bool beyond = q.high ? v > lim.threshold : v < lim.threshold;
      const bool clear = q.high ? v < lim.clear_point : v > lim.clear_point;
      if (q.active[l]) {
        if (clear) q.active[l] = false;
      } else if (beyond) {
        if (!q.pending[l]) {
          q.pending[l] = true;
          q.pending_since_ns[l] = t;
        }
        if (t - q.pending_since_ns[l] >= lim.on_delay_ns) {
          q.active[l] = true;
          q.pending[l] = false;
        }
      } else {
        q.pending[l] = false;
      }
    }
  }
  if (q.active[kShutdownSlot]) q.latched = true;
  const GuardLevel now = q.latched ? GuardLevel::kShutdown : unlatched_level(q);
  if (now != before) {
    if (invalid) {
      emit(t, crank, i, before, now, GuardReason::kInvalidValue, 0, v, kNaN);
    } else if (now > before) {
      emit(t, crank, i, before, now, GuardReason::kExceeded, 0, v, q.limit[slot_of(now)].threshold);
    } else {
      const Limit& left = q.limit[slot_of(before)];
      emit(t, crank, i, before, now, GuardReason::kCleared, 0, v,
           left.enabled ? left.clear_point : kNaN);
    }
  }
  q.level = now;
}

void Guard::step_discrete(std::size_t i, bool bad, std::uint8_t detail, std::int64_t t,
                          double crank) noexcept {
  Quantity& q = q_[i];
  const GuardLevel before = q.level;
  q.active = {};
  if (bad) q.active[slot_of(q.fail_level)] = true;
  if (q.active[kShutdownSlot]) q.latched = true;
  const GuardLevel now = q.latched ? GuardLevel::kShutdown : unlatched_level(q);
  if (now != before) {
    const bool loop = i == kLoopHealthIndex;
    const GuardReason why =
        bad ? (loop ? (detail != 0 ? GuardReason::kBusFault : GuardReason::kLoopOverruns)
                    : GuardReason::kInputInvalid)
            : (loop ? GuardReason::kLoopRecovered : GuardReason::kInputRestored);
    emit(t, crank, i, before, now, why, bad ? detail : 0, bad ? 1.0 : 0.0, kNaN);
  }
  q.level = now;
}

GuardLevel Guard::step(const GuardInputs& in, std::int64_t time_ns, double crank_deg) noexcept {
  for (std::size_t i = 0; i < kAnalogCount; ++i) {
    if (q_[i].monitored) step_analog(i, in.value[i], time_ns, crank_deg);
  }
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    const std::size_t i = kAnalogCount + c;
    if (!q_[i].monitored) continue;
    const ChannelStatus s = in.channel[c];
    step_discrete(i, is_invalid(s), static_cast<std::uint8_t>(s), time_ns, crank_deg);
  }
  if (q_[kLoopHealthIndex].monitored) {
    // Escalated statistics, or the CAN controller error-passive / bus-off (the detail says
    // which: 0 statistics, else the controller state).
    const bool bus_fault = in.bus_state >= kBusFaultState;
    step_discrete(kLoopHealthIndex, in.loop_escalated || bus_fault,
                  in.loop_escalated ? std::uint8_t{0} : in.bus_state, time_ns, crank_deg);
  }
  GuardLevel overall = GuardLevel::kOk;
  for (const Quantity& q : q_) overall = q.level > overall ? q.level : overall;
  overall_ = overall;
  return overall_;
}

ResetResult Guard::reset(std::int64_t time_ns, double crank_deg) noexcept {
  bool any = false;
  for (std::size_t i = 0; i < kQuantityCount; ++i) {
    const Quantity& q = q_[i];
    if (!q.latched) continue;
    any = true;
    // The cause: SHUTDOWN still active without the latch.
    if (q.active[kShutdownSlot]) {
      emit(time_ns, crank_deg, i, q.level, q.level, GuardReason::kResetRefused, 0, kNaN, kNaN);
      return {ResetStatus::kCausePersists, i};
    }
  }
  if (!any) return {ResetStatus::kNothingLatched, 0};
  GuardLevel overall = GuardLevel::kOk;
  for (std::size_t i = 0; i < kQuantityCount; ++i) {
    Quantity& q = q_[i];
    if (q.latched) {
      q.latched = false;
      const GuardLevel now = unlatched_level(q);
      emit(time_ns, crank_deg, i, q.level, now, GuardReason::kReset, 0, kNaN, kNaN);
      q.level = now;
    }
    overall = q.level > overall ? q.level : overall;
  }
  overall_ = overall;
  return {ResetStatus::kAccepted, 0};
}

}  // namespace ringguard::rt
