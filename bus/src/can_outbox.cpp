#include "ringguard/bus/can_outbox.hpp"

#include "ringguard/bus/e2e.hpp"

namespace ringguard::bus {

namespace {
constexpr std::size_t slot_index(OutboxSlot s) noexcept { return static_cast<std::size_t>(s); }
}  // namespace

void CanOutbox::post(const GuardStateMsg& m) noexcept {
  const bool changed = m.changed || (guard_pending_ && guard_.changed);
  if (guard_pending_) ++counters_.guard_merged;
  guard_ = m;
  guard_.changed = changed;
  guard_pending_ = true;
}

template <class Msg>
void CanOutbox::post_slot(Msg& member, OutboxSlot slot, const Msg& m) noexcept {
  bool& posted = posted_[slot_index(slot)];
  if (posted) ++counters_.telemetry_superseded;
  member = m;
  posted = true;
}

void CanOutbox::post(const HeartbeatMsg& m) noexcept {
  post_slot(heartbeat_, OutboxSlot::kHeartbeat, m);
}
void CanOutbox::post(const FilmSummaryMsg& m) noexcept {
  post_slot(film_, OutboxSlot::kFilmSummary, m);
}
void CanOutbox::post(const SapphireRiskMsg& m) noexcept {
  post_slot(risk_, OutboxSlot::kSapphireRisk, m);
}
void CanOutbox::post(const SapphireThermalMsg& m) noexcept {
  post_slot(thermal_, OutboxSlot::kSapphireThermal, m);
}
void CanOutbox::post(const WearMsg& m) noexcept { post_slot(wear_, OutboxSlot::kWear, m); }

template <class Msg>
TxStatus CanOutbox::send_one(Msg& m, std::size_t counter_index) noexcept {
  // The counter is consumed by every frame handed to send(), whatever becomes of it.
  m.counter = counter_[counter_index];
  counter_[counter_index] = next_alive_counter(counter_[counter_index]);
  CanFrame f;
  (void)encode(m, f);  // kSaturated frames are valid; the clamping is documented per signal
  const TxStatus s = transport_->send(f);
  if (s != TxStatus::kOk && !is_queue_full(s)) ++counters_.send_failures;
  return s;
}

FlushResult CanOutbox::flush() noexcept {
  FlushResult r;
  ++counters_.cycles;
  bool blocked = false;
  if (guard_pending_) {
    r.guard_attempted = true;
    r.guard_status = send_one(guard_, 0);
    if (r.guard_status == TxStatus::kOk) {
      guard_pending_ = false;
      ++counters_.guard_sent;
    } else {
      ++counters_.guard_deferred;
      blocked = true;
    }
  }
  const auto telemetry = [&](OutboxSlot slot, auto& msg) noexcept {
    const std::size_t i = slot_index(slot);
    if (!posted_[i]) return;
    posted_[i] = false;
    if (!blocked) {
      const TxStatus s = send_one(msg, 1 + i);
      if (s == TxStatus::kOk) {
        ++counters_.telemetry_sent;
        ++r.telemetry_sent;
        return;
      }
      if (is_queue_full(s)) blocked = true;
    }
    ++counters_.telemetry_dropped;
    ++counters_.dropped_by_slot[i];
    ++r.telemetry_dropped;
  };
  telemetry(OutboxSlot::kHeartbeat, heartbeat_);
  telemetry(OutboxSlot::kFilmSummary, film_);
  telemetry(OutboxSlot::kSapphireRisk, risk_);
  telemetry(OutboxSlot::kSapphireThermal, thermal_);
  telemetry(OutboxSlot::kWear, wear_);
  return r;
}

std::uint8_t CanOutbox::next_counter(std::uint32_t id) const noexcept {
  switch (id) {
    case kIdGuardState:
      return counter_[0];
    case kIdHeartbeat:
      return counter_[1 + slot_index(OutboxSlot::kHeartbeat)];
    case kIdFilmSummary:
      return counter_[1 + slot_index(OutboxSlot::kFilmSummary)];
    case kIdSapphireRisk:
      return counter_[1 + slot_index(OutboxSlot::kSapphireRisk)];
    case kIdSapphireThermal:
      return counter_[1 + slot_index(OutboxSlot::kSapphireThermal)];
    case kIdWear:
      return counter_[1 + slot_index(OutboxSlot::kWear)];
    default:
      return 0;
  }
}

}  // namespace ringguard::bus
