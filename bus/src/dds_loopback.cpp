// The in-process loopback transport (dds_loopback.hpp). Its rules follow what Cyclone DDS
// 0.10 was seen to do on the same calls (tests/unit/test_dds_contract.cpp runs both): a
// writer is alive on match (every topic; heartbeat: until one lease passes without a
// heartbeat), a deadline miss is counted once per deadline while an instance is silent —
// also after its writers left — and a writer that leaves is removed from the liveliness and
// match counts.
#include "ringguard/bus/dds_loopback.hpp"

#include <pthread.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "ringguard/bus/dds_endpoint.hpp"

namespace ringguard::bus::dds {

namespace {

using Clock = std::chrono::steady_clock;
using Ns = std::int64_t;

Ns now_ns() noexcept {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

constexpr Ns kInfinite = INT64_MAX;
Ns or_infinite(Ns v) noexcept { return v == 0 ? kInfinite : v; }

// The deadline a telemetry-class topic offers (writer) or requests (reader); kInfinite for
// the other classes.
Ns deadline_of(Topic t, const BusConfig& cfg) noexcept { return or_infinite(deadline_ns(t, cfg)); }

}  // namespace

struct LoopbackBus::Endpoint {
  Endpoint(const BusConfig& cfg, BusHandler& handler, Doorbell& bell) : core(cfg, handler, bell) {}

  detail::EndpointCore core;
  bool leaving{false};

  // Writer side. The transient-local history of GuardStatus: newest sample per quantity.
  std::array<GuardStatus, kGuardQuantityCount> status_history{};
  std::array<bool, kGuardQuantityCount> status_have{};
  std::array<std::uint32_t, kTopicCount> offered_incompatible{};

  // Reader side, per topic.
  struct WriterState {
    bool alive{true};
    Ns lease_expires{kInfinite};  // heartbeat only
  };
  struct ReaderTopic {
    std::map<Endpoint*, WriterState> writers;  // matched writers
    std::map<std::uint32_t, Ns> deadline_due;  // instance (engine_id) → next miss
    std::uint32_t deadline_missed{0};
    std::uint32_t incompatible{0};
  };
  std::array<ReaderTopic, kTopicCount> rt{};
  std::array<std::set<Endpoint*>, kTopicCount> matched_readers{};  // writer side
};

struct LoopbackNetwork::Impl {
  Impl() : thread([this] { run(); }) {}
  ~Impl() {
    {
      std::lock_guard<std::mutex> lock(mu);
      stop = true;
    }
    bell.ring();
    thread.join();
  }

  using Endpoint = LoopbackBus::Endpoint;

  // ---- attach / detach (caller's thread) ----
  void attach(Endpoint* e) {
    std::unique_lock<std::mutex> lock(mu);
    endpoints.push_back(e);
    dirty = true;
  }
  void detach(Endpoint* e) {
    std::unique_lock<std::mutex> lock(mu);
    e->leaving = true;
    dirty = true;
    bell.ring();
    cv.wait(lock,
            [&] { return std::find(endpoints.begin(), endpoints.end(), e) == endpoints.end(); });
  }

  // ---- the dispatcher thread ----
  void run() noexcept {
    (void)pthread_setname_np(pthread_self(), "rg-dds-loop");
    std::unique_lock<std::mutex> lock(mu);
    for (;;) {
      if (dirty) {
        dirty = false;
        rematch();
        cv.notify_all();
      }
      bool any = false;
      for (Endpoint* w : endpoints) any |= drain(*w);
      timers(now_ns());
      if (stop) return;  // every bus was destroyed first (the destructor's precondition)
      if (any) continue;
      const Ns wait = std::clamp<Ns>(next_timer() - now_ns(), 0, 50'000'000);
      lock.unlock();
      (void)bell.wait_for(std::chrono::nanoseconds(wait));
      lock.lock();
    }
  }

  static bool compatible(Topic t, const BusConfig& writer, const BusConfig& reader) noexcept {
    if (deadline_of(t, reader) < deadline_of(t, writer)) return false;
    if (t == Topic::kHeartbeat && reader.heartbeat_lease_ns < writer.heartbeat_lease_ns) {
      return false;
    }
    return true;
  }

  void event(Endpoint& e, BusEventKind kind, Topic t, std::int32_t count, std::int32_t change,
             std::int32_t alive = 0, std::int32_t not_alive = 0) noexcept {
    BusEvent ev;
    ev.kind = kind;
    ev.topic = t;
    ev.count = count;
    ev.change = change;
    ev.alive = alive;
    ev.not_alive = not_alive;
    e.core.event(ev);
  }

  void liveliness_event(Endpoint& r, Topic t, std::int32_t change) noexcept {
    std::int32_t alive = 0, not_alive = 0;
    for (const auto& [w, s] : r.rt[static_cast<std::size_t>(t)].writers) {
      (s.alive ? alive : not_alive) += 1;
    }
    event(r, BusEventKind::kLivelinessChanged, t, alive, change, alive, not_alive);
  }

  // Recomputes every (writer, reader) pair; reports changes; removes leaving endpoints
  // after their queues were delivered.
  void rematch() noexcept {
    for (Endpoint* e : endpoints) {
      if (e->leaving) (void)drain(*e);
    }
    std::vector<Endpoint*> staying;
    for (Endpoint* e : endpoints) {
      if (!e->leaving) staying.push_back(e);
    }
    const Ns now = now_ns();
    for (std::size_t i = 0; i < kTopicCount; ++i) {
      const auto t = static_cast<Topic>(i);
      // Lost pairs first (a leaving writer or reader).
      for (Endpoint* r : endpoints) {
        auto& rt = r->rt[i];
        for (auto it = rt.writers.begin(); it != rt.writers.end();) {
          Endpoint* w = it->first;
          if (!w->leaving && !r->leaving) {
            ++it;
            continue;
          }
          it = rt.writers.erase(it);
          w->matched_readers[i].erase(r);
          if (!r->leaving) {
            liveliness_event(*r, t, -1);
            event(*r, BusEventKind::kSubscriptionMatched, t,
                  static_cast<std::int32_t>(rt.writers.size()), -1);
          }
          if (!w->leaving) {
            event(*w, BusEventKind::kPublicationMatched, t,
                  static_cast<std::int32_t>(w->matched_readers[i].size()), -1);
          }
        }
      }
      // New pairs.
      for (Endpoint* w : staying) {
        if (!w->core.config().writes.contains(t)) continue;
        for (Endpoint* r : staying) {
          if (!r->core.config().reads.contains(t)) continue;
          auto& rt = r->rt[i];
          if (rt.writers.count(w) != 0) continue;
          if (!compatible(t, w->core.config(), r->core.config())) {
            if (w->matched_readers[i].count(r) == 0 && !incompatible_seen.count({w, r, i})) {
              incompatible_seen.insert({w, r, i});
              event(*r, BusEventKind::kIncompatibleQos, t,
                    static_cast<std::int32_t>(++rt.incompatible), 1);
              event(*w, BusEventKind::kIncompatibleQos, t,
                    static_cast<std::int32_t>(++w->offered_incompatible[i]), 1);
            }
            continue;
          }
          Endpoint::WriterState s;
          if (t == Topic::kHeartbeat) s.lease_expires = now + w->core.config().heartbeat_lease_ns;
          rt.writers.emplace(w, s);
          w->matched_readers[i].insert(r);
          event(*r, BusEventKind::kSubscriptionMatched, t,
                static_cast<std::int32_t>(rt.writers.size()), 1);
          liveliness_event(*r, t, 1);
          event(*w, BusEventKind::kPublicationMatched, t,
                static_cast<std::int32_t>(w->matched_readers[i].size()), 1);
          if (t == Topic::kGuardStatus) {  // transient local: the writer's history first
            for (std::size_t q = 0; q < kGuardQuantityCount; ++q) {
              if (w->status_have[q]) receive(*r, w, w->status_history[q]);
            }
          }
        }
      }
    }
    // Forget incompatibility records of leaving endpoints.
    for (auto it = incompatible_seen.begin(); it != incompatible_seen.end();) {
      const bool gone = std::get<0>(*it)->leaving || std::get<1>(*it)->leaving;
      it = gone ? incompatible_seen.erase(it) : std::next(it);
    }
    endpoints.swap(staying);
  }

  // One sample arriving at reader r from writer w.
  template <class M>
  void receive(Endpoint& r, Endpoint* w, const M& m) noexcept {
    constexpr Topic t = TopicOf<M>::kTopic;
    auto& rt = r.rt[static_cast<std::size_t>(t)];
    const Ns dl = deadline_of(t, r.core.config());
    if (dl != kInfinite) rt.deadline_due[m.engine_id] = now_ns() + dl;
    if constexpr (t == Topic::kHeartbeat) {  // a heartbeat write asserts its liveliness
      auto it = rt.writers.find(w);
      if (it != rt.writers.end()) {
        it->second.lease_expires = now_ns() + w->core.config().heartbeat_lease_ns;
        if (!it->second.alive) {
          it->second.alive = true;
          liveliness_event(r, t, 1);
        }
      }
    }
    r.core.deliver(m);
  }

  template <class M>
  bool drain_topic(Endpoint& w) noexcept {
    constexpr Topic t = TopicOf<M>::kTopic;
    constexpr auto i = static_cast<std::size_t>(t);
    bool any = false;
    M m;
    while (w.core.pop(m)) {
      any = true;
      if constexpr (t == Topic::kGuardStatus) {
        const auto q = static_cast<std::size_t>(m.quantity);
        w.status_history[q] = m;
        w.status_have[q] = true;
      }
      // Handlers may publish (their queues only) but never attach or detach: the reader set
      // cannot change during this loop.
      for (Endpoint* r : w.matched_readers[i]) receive(*r, &w, m);
      w.core.note_written(t, 0);
    }
    return any;
  }
  bool drain(Endpoint& w) noexcept {
    bool any = false;
    detail::for_each_message_type([&](auto tag) {
      using M = typename decltype(tag)::type;
      if (w.core.config().writes.contains(TopicOf<M>::kTopic)) any |= drain_topic<M>(w);
    });
    return any;
  }

  void timers(Ns now) noexcept {
    for (Endpoint* r : endpoints) {
      for (std::size_t i = 0; i < kTopicCount; ++i) {
        auto& rt = r->rt[i];
        const auto t = static_cast<Topic>(i);
        const Ns dl = deadline_of(t, r->core.config());
        for (auto& [engine, due] : rt.deadline_due) {
          if (due > now) continue;
          // Missed once per deadline that passed silently (re-armed from the miss). Entries
          // exist only for finite deadlines (receive()), so dl is finite here.
          const Ns missed = (now - due) / dl + 1;
          due += missed * dl;
          const auto change = static_cast<std::int32_t>(missed);
          rt.deadline_missed += static_cast<std::uint32_t>(change);
          event(*r, BusEventKind::kDeadlineMissed, t, static_cast<std::int32_t>(rt.deadline_missed),
                change);
        }
        if (t != Topic::kHeartbeat) continue;
        for (auto& [w, s] : rt.writers) {
          if (s.alive && s.lease_expires <= now) {
            s.alive = false;
            liveliness_event(*r, t, -1);
          }
        }
      }
    }
  }

  Ns next_timer() const noexcept {
    Ns next = kInfinite;
    for (const Endpoint* r : endpoints) {
      for (const auto& rt : r->rt) {
        for (const auto& [engine, due] : rt.deadline_due) next = std::min(next, due);
        for (const auto& [w, s] : rt.writers) {
          if (s.alive) next = std::min(next, s.lease_expires);
        }
      }
    }
    return next;
  }

  Doorbell bell;
  std::mutex mu;
  std::condition_variable cv;
  std::vector<Endpoint*> endpoints;
  std::set<std::tuple<const Endpoint*, const Endpoint*, std::size_t>> incompatible_seen;
  bool dirty{false};
  bool stop{false};
  std::thread thread;  // last: started after everything above exists
};

LoopbackNetwork::LoopbackNetwork() : impl_(std::make_unique<Impl>()) {}
LoopbackNetwork::~LoopbackNetwork() = default;

LoopbackBus::LoopbackBus(LoopbackNetwork& net, const BusConfig& cfg, BusHandler& handler)
    : net_(*net.impl_), ep_(std::make_unique<Endpoint>(cfg, handler, net.impl_->bell)) {
  net_.attach(ep_.get());
  net_.bell.ring();
}

LoopbackBus::~LoopbackBus() {
  ep_->core.stop();
  net_.detach(ep_.get());
}

PublishStatus LoopbackBus::publish(const RingFilm& m) noexcept { return ep_->core.enqueue(m); }
PublishStatus LoopbackBus::publish(const WearState& m) noexcept { return ep_->core.enqueue(m); }
PublishStatus LoopbackBus::publish(const SapphireRisk& m) noexcept { return ep_->core.enqueue(m); }
PublishStatus LoopbackBus::publish(const LoopStatistics& m) noexcept {
  return ep_->core.enqueue(m);
}
PublishStatus LoopbackBus::publish(const GuardStatus& m) noexcept { return ep_->core.enqueue(m); }
PublishStatus LoopbackBus::publish(const Heartbeat& m) noexcept { return ep_->core.enqueue(m); }
PublishStatus LoopbackBus::publish(const EngineState& m) noexcept { return ep_->core.enqueue(m); }
PublishStatus LoopbackBus::publish(const Command& m) noexcept { return ep_->core.enqueue(m); }
PublishStatus LoopbackBus::publish(const CommandAck& m) noexcept { return ep_->core.enqueue(m); }
bool LoopbackBus::flush(std::int64_t timeout_ns) noexcept {
  return ep_->core.wait_drained(timeout_ns);
}
TopicCounters LoopbackBus::counters(Topic t) const noexcept { return ep_->core.snapshot(t); }
const BusConfig& LoopbackBus::config() const noexcept { return ep_->core.config(); }

}  // namespace ringguard::bus::dds
