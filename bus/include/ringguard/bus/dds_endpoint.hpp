// What CycloneBus and LoopbackBus share (issue 8): the publish side (validate, stamp, the
// per-topic PublishQueue, the doorbell, the counters) and the receive side (engine filter,
// validation, the bus's own command answers, the handler call), so that both transports
// apply the same rules by construction. Internal to the bus room; the interface is
// dds_bus.hpp.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <tuple>
#include <type_traits>

#include "ringguard/bus/dds_bus.hpp"
#include "ringguard/bus/dds_queue.hpp"

namespace ringguard::bus::dds::detail {

/// The counters of one topic, updated from any thread (relaxed: they are statistics).
struct AtomicCounters {
  std::atomic<std::uint64_t> queued{0}, written{0}, dropped_full{0}, refused_invalid{0};
  std::atomic<std::uint64_t> write_errors{0};
  std::atomic<std::int32_t> last_write_error{0};
  std::atomic<std::uint64_t> received{0}, rejected{0}, filtered{0}, auto_acked{0};
  std::atomic<std::int32_t> matched{0}, alive_writers{0}, not_alive_writers{0};
  std::atomic<std::uint32_t> deadline_missed{0}, incompatible_qos{0};
};

/// Calls the handler function of M.
void call_handler(BusHandler& h, const RingFilm& m) noexcept;
void call_handler(BusHandler& h, const WearState& m) noexcept;
void call_handler(BusHandler& h, const SapphireRisk& m) noexcept;
void call_handler(BusHandler& h, const LoopStatistics& m) noexcept;
void call_handler(BusHandler& h, const GuardStatus& m) noexcept;
void call_handler(BusHandler& h, const Heartbeat& m) noexcept;
void call_handler(BusHandler& h, const EngineState& m) noexcept;
void call_handler(BusHandler& h, const Command& m) noexcept;
void call_handler(BusHandler& h, const CommandAck& m) noexcept;

/// Calls f(TypeTag<M>{}) for each message type, in Topic order.
template <class M>
struct TypeTag {
  using type = M;
};
template <class F>
void for_each_message_type(F&& f) {
  f(TypeTag<RingFilm>{});
  f(TypeTag<WearState>{});
  f(TypeTag<SapphireRisk>{});
  f(TypeTag<LoopStatistics>{});
  f(TypeTag<GuardStatus>{});
  f(TypeTag<Heartbeat>{});
  f(TypeTag<EngineState>{});
  f(TypeTag<Command>{});
  f(TypeTag<CommandAck>{});
}

class EndpointCore {
 public:
  /// check(cfg) (throws std::invalid_argument); allocates the queues of the written topics.
  /// `bell` is rung on every accepted publish (owned by the transport, outlives this).
  EndpointCore(const BusConfig& cfg, BusHandler& handler, Doorbell& bell);

  [[nodiscard]] const BusConfig& config() const noexcept { return cfg_; }
  [[nodiscard]] BusHandler& handler() noexcept { return handler_; }
  [[nodiscard]] AtomicCounters& counters(Topic t) noexcept {
    return counters_[static_cast<std::size_t>(t)];
  }
  [[nodiscard]] TopicCounters snapshot(Topic t) const noexcept;

  /// publish(): validate, stamp, push, ring. Lock-free, no allocation.
  template <class M>
  PublishStatus enqueue(const M& m) noexcept {
    constexpr Topic topic = TopicOf<M>::kTopic;
    if (stopped_.load(std::memory_order_acquire)) return PublishStatus::kStopped;
    if (!cfg_.writes.contains(topic)) return PublishStatus::kNotWriter;
    AtomicCounters& c = counters(topic);
    M stamped = m;
    stamped.engine_id = cfg_.engine_id;
    stamped.version = TopicOf<M>::kVersion;
    if (!validate(stamped)) {
      c.refused_invalid.fetch_add(1, std::memory_order_relaxed);
      return PublishStatus::kInvalid;
    }
    if (!queue<M>()->try_push(stamped)) {
      c.dropped_full.fetch_add(1, std::memory_order_relaxed);
      return PublishStatus::kQueueFull;
    }
    c.queued.fetch_add(1, std::memory_order_relaxed);
    bell_.ring();
    return PublishStatus::kOk;
  }

  /// The publisher thread: the next queued sample of M (false: none, or not written).
  template <class M>
  bool pop(M& out) noexcept {
    auto& q = queue<M>();
    return q && q->try_pop(out);
  }
  /// The publisher thread, after writing one sample: rc = 0 success, else DDS_RETCODE_*.
  void note_written(Topic t, std::int32_t rc) noexcept;

  /// The receive thread: one sample as it came off the transport. Filters other engines,
  /// drops invalid samples, answers commands the bus refuses by itself, else calls the
  /// handler.
  template <class M>
  void deliver(const M& m) noexcept {
    AtomicCounters& c = counters(TopicOf<M>::kTopic);
    if (!cfg_.all_engines && m.engine_id != cfg_.engine_id) {
      c.filtered.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    if constexpr (std::is_same_v<M, Command>) {
      if (answer_by_bus(m)) return;
    }
    if (!validate(m)) {
      reject(TopicOf<M>::kTopic);
      return;
    }
    c.received.fetch_add(1, std::memory_order_relaxed);
    call_handler(handler_, m);
  }

  /// The receive thread: a status change; updates the counters and calls on_event.
  void event(const BusEvent& e) noexcept;

  /// publish() refuses from now on (kStopped).
  void stop() noexcept { stopped_.store(true, std::memory_order_release); }
  /// Every sample queued so far written or failed.
  [[nodiscard]] bool drained() const noexcept;
  /// Polls drained() every 1 ms up to timeout_ns.
  bool wait_drained(std::int64_t timeout_ns) const noexcept;

 private:
  template <class M>
  std::unique_ptr<PublishQueue<M>>& queue() noexcept {
    return std::get<std::unique_ptr<PublishQueue<M>>>(queues_);
  }
  bool answer_by_bus(const Command& m) noexcept;
  void reject(Topic t) noexcept;

  BusConfig cfg_;
  BusHandler& handler_;
  Doorbell& bell_;
  std::atomic<bool> stopped_{false};
  std::array<AtomicCounters, kTopicCount> counters_{};
  std::tuple<std::unique_ptr<PublishQueue<RingFilm>>, std::unique_ptr<PublishQueue<WearState>>,
             std::unique_ptr<PublishQueue<SapphireRisk>>,
             std::unique_ptr<PublishQueue<LoopStatistics>>,
             std::unique_ptr<PublishQueue<GuardStatus>>, std::unique_ptr<PublishQueue<Heartbeat>>,
             std::unique_ptr<PublishQueue<EngineState>>, std::unique_ptr<PublishQueue<Command>>,
             std::unique_ptr<PublishQueue<CommandAck>>>
      queues_;
};

}  // namespace ringguard::bus::dds::detail
