// The bus interface's shared parts (dds_bus.hpp, dds_endpoint.hpp): presets, the
// configuration check, names, and EndpointCore — the rules both transports apply.
#include "ringguard/bus/dds_bus.hpp"

#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>

#include "ringguard/bus/dds_endpoint.hpp"

namespace ringguard::bus::dds {

BusConfig guard_bus_config(std::uint32_t engine_id) noexcept {
  BusConfig c;
  c.engine_id = engine_id;
  c.writes = kGuardWrites;
  c.reads = kGuardReads;
  return c;
}

BusConfig cell_bus_config(std::uint32_t engine_id) noexcept {
  BusConfig c;
  c.engine_id = engine_id;
  c.writes = kCellWrites;
  c.reads = kCellReads;
  return c;
}

namespace {

[[noreturn]] void bad(const char* field, const std::string& value, const char* range) {
  throw std::invalid_argument(std::string("ringguard bus config: ") + field + " = " + value +
                              " is outside the accepted range " + range);
}

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kMinute = 60'000 * kMs;

}  // namespace

void check(const BusConfig& cfg) {
  if (cfg.engine_id < 1) bad("engine_id", std::to_string(cfg.engine_id), "[1, 4294967295]");
  const auto deadline = [](const char* field, std::int64_t v) {
    if (v != 0 && (v < kMs || v > kMinute)) {
      bad(field, std::to_string(v), "0 (none) or [1e6, 6e10] ns (1 ms ... 60 s)");
    }
  };
  deadline("telemetry_deadline_ns", cfg.telemetry_deadline_ns);
  deadline("statistics_deadline_ns", cfg.statistics_deadline_ns);
  deadline("input_deadline_ns", cfg.input_deadline_ns);
  if (cfg.heartbeat_lease_ns < kMs || cfg.heartbeat_lease_ns > kMinute) {
    bad("heartbeat_lease_ns", std::to_string(cfg.heartbeat_lease_ns),
        "[1e6, 6e10] ns (1 ms ... 60 s)");
  }
  if (cfg.queue_capacity < 1 || cfg.queue_capacity > 4096) {
    bad("queue_capacity", std::to_string(cfg.queue_capacity), "[1, 4096]");
  }
  if (cfg.command_history < 1 || cfg.command_history > 256) {
    bad("command_history", std::to_string(cfg.command_history), "[1, 256]");
  }
  if (cfg.writes.empty() && cfg.reads.empty()) {
    bad("writes/reads", "{}", "at least one topic");
  }
}

std::int64_t deadline_ns(Topic t, const BusConfig& cfg) noexcept {
  if (traffic_class(t) != TrafficClass::kTelemetry) return 0;
  if (t == Topic::kEngineState) return cfg.input_deadline_ns;
  if (t == Topic::kLoopStatistics) return cfg.statistics_deadline_ns;
  return cfg.telemetry_deadline_ns;
}

const char* publish_status_name(PublishStatus s) noexcept {
  switch (s) {
    case PublishStatus::kOk:
      return "ok";
    case PublishStatus::kQueueFull:
      return "queue_full";
    case PublishStatus::kNotWriter:
      return "not_writer";
    case PublishStatus::kInvalid:
      return "invalid";
    case PublishStatus::kStopped:
      return "stopped";
  }
  return "?";
}

const char* bus_event_kind_name(BusEventKind k) noexcept {
  switch (k) {
    case BusEventKind::kPublicationMatched:
      return "publication_matched";
    case BusEventKind::kSubscriptionMatched:
      return "subscription_matched";
    case BusEventKind::kDeadlineMissed:
      return "deadline_missed";
    case BusEventKind::kLivelinessChanged:
      return "liveliness_changed";
    case BusEventKind::kIncompatibleQos:
      return "incompatible_qos";
    case BusEventKind::kSampleLost:
      return "sample_lost";
    case BusEventKind::kSampleRejected:
      return "sample_rejected";
  }
  return "?";
}

namespace detail {

void call_handler(BusHandler& h, const RingFilm& m) noexcept { h.on_ring_film(m); }
void call_handler(BusHandler& h, const WearState& m) noexcept { h.on_wear_state(m); }
void call_handler(BusHandler& h, const SapphireRisk& m) noexcept { h.on_sapphire_risk(m); }
void call_handler(BusHandler& h, const LoopStatistics& m) noexcept { h.on_loop_statistics(m); }
void call_handler(BusHandler& h, const GuardStatus& m) noexcept { h.on_guard_status(m); }
void call_handler(BusHandler& h, const Heartbeat& m) noexcept { h.on_heartbeat(m); }
void call_handler(BusHandler& h, const EngineState& m) noexcept { h.on_engine_state(m); }
void call_handler(BusHandler& h, const Command& m) noexcept { h.on_command(m); }
void call_handler(BusHandler& h, const CommandAck& m) noexcept { h.on_command_ack(m); }

EndpointCore::EndpointCore(const BusConfig& cfg, BusHandler& handler, Doorbell& bell)
    : cfg_(cfg), handler_(handler), bell_(bell) {
  check(cfg_);
  for_each_message_type([this](auto tag) {
    using M = typename decltype(tag)::type;
    if (cfg_.writes.contains(TopicOf<M>::kTopic)) {
      queue<M>() = std::make_unique<PublishQueue<M>>(cfg_.queue_capacity);
    }
  });
}

TopicCounters EndpointCore::snapshot(Topic t) const noexcept {
  const AtomicCounters& a = counters_[static_cast<std::size_t>(t)];
  constexpr auto r = std::memory_order_relaxed;
  TopicCounters c;
  c.queued = a.queued.load(r);
  c.written = a.written.load(r);
  c.dropped_full = a.dropped_full.load(r);
  c.refused_invalid = a.refused_invalid.load(r);
  c.write_errors = a.write_errors.load(r);
  c.last_write_error = a.last_write_error.load(r);
  c.received = a.received.load(r);
  c.rejected = a.rejected.load(r);
  c.filtered = a.filtered.load(r);
  c.auto_acked = a.auto_acked.load(r);
  c.matched = a.matched.load(r);
  c.alive_writers = a.alive_writers.load(r);
  c.not_alive_writers = a.not_alive_writers.load(r);
  c.deadline_missed = a.deadline_missed.load(r);
  c.incompatible_qos = a.incompatible_qos.load(r);
  return c;
}

void EndpointCore::note_written(Topic t, std::int32_t rc) noexcept {
  AtomicCounters& c = counters(t);
  if (rc == 0) {
    c.written.fetch_add(1, std::memory_order_relaxed);
  } else {
    c.last_write_error.store(rc, std::memory_order_relaxed);
    c.write_errors.fetch_add(1, std::memory_order_relaxed);
  }
}

bool EndpointCore::answer_by_bus(const Command& m) noexcept {
  if (m.sender_id < 1 || m.sequence_number < 1) return false;  // unanswerable: rejected
  AckReason reason = AckReason::kNone;
  if (m.version != kCommandVersion) {
    reason = AckReason::kUnsupportedVersion;
  } else if (m.code != CommandCode::kResetGuard) {
    reason = AckReason::kUnknownCode;
  } else {
    return false;
  }
  counters(Topic::kCommand).auto_acked.fetch_add(1, std::memory_order_relaxed);
  if (cfg_.writes.contains(Topic::kCommandAck)) {
    CommandAck ack;
    ack.sender_id = m.sender_id;
    ack.sequence_number = m.sequence_number;
    ack.time_ns = m.time_ns;
    ack.code = m.code <= CommandCode::kResetGuard ? m.code : CommandCode::kNone;
    ack.status = AckStatus::kRefused;
    ack.reason = reason;
    (void)enqueue(ack);
  }
  return true;
}

void EndpointCore::reject(Topic t) noexcept {
  AtomicCounters& c = counters(t);
  const auto total = c.rejected.fetch_add(1, std::memory_order_relaxed) + 1;
  BusEvent e;
  e.kind = BusEventKind::kSampleRejected;
  e.topic = t;
  e.count = static_cast<std::int32_t>(total);
  e.change = 1;
  handler_.on_event(e);
}

void EndpointCore::event(const BusEvent& e) noexcept {
  AtomicCounters& c = counters(e.topic);
  constexpr auto r = std::memory_order_relaxed;
  switch (e.kind) {
    case BusEventKind::kPublicationMatched:
    case BusEventKind::kSubscriptionMatched:
      c.matched.store(e.count, r);
      break;
    case BusEventKind::kDeadlineMissed:
      c.deadline_missed.store(static_cast<std::uint32_t>(e.count), r);
      break;
    case BusEventKind::kLivelinessChanged:
      c.alive_writers.store(e.alive, r);
      c.not_alive_writers.store(e.not_alive, r);
      break;
    case BusEventKind::kIncompatibleQos:
      c.incompatible_qos.store(static_cast<std::uint32_t>(e.count), r);
      break;
    case BusEventKind::kSampleLost:
    case BusEventKind::kSampleRejected:
      break;
  }
  handler_.on_event(e);
}

bool EndpointCore::drained() const noexcept {
  for (std::size_t i = 0; i < kTopicCount; ++i) {
    const AtomicCounters& c = counters_[i];
    const auto done =
        c.written.load(std::memory_order_acquire) + c.write_errors.load(std::memory_order_acquire);
    if (done < c.queued.load(std::memory_order_acquire)) return false;
  }
  return true;
}

bool EndpointCore::wait_drained(std::int64_t timeout_ns) const noexcept {
  const auto until = std::chrono::steady_clock::now() + std::chrono::nanoseconds(timeout_ns);
  while (!drained()) {
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

}  // namespace detail
}  // namespace ringguard::bus::dds
