#include "can_adapter.hpp"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "ringguard/rt/session_log.hpp"

namespace ringguard::daemon {

namespace {
constexpr std::int64_t kSlowPeriodNs = 100'000'000;  // RG_Heartbeat and RG_Wear: 100 ms
constexpr std::uint8_t kMaxCounterStep = 2;          // a sender deferring one frame is fine

}  // namespace

CanAdapter::CanAdapter(std::string interface, rt::Loop& loop, SessionRecord* record)
    : interface_(std::move(interface)),
      loop_(loop),
      record_(record),
      mapper_(loop.ir_zone_count()),
      monitors_{bus::CounterMonitor(kMaxCounterStep), bus::CounterMonitor(kMaxCounterStep),
                bus::CounterMonitor(kMaxCounterStep), bus::CounterMonitor(kMaxCounterStep),
                bus::CounterMonitor(kMaxCounterStep)} {
  last_reason_.fill(rt::GuardReason::kExceeded);
}

CanAdapter::~CanAdapter() { stop(); }

bool CanAdapter::open(std::string& error) {
  const std::array<bus::CanFilter, 5> inputs{bus::exact_standard_filter(bus::kIdEngineState),
                                             bus::exact_standard_filter(bus::kIdPressures),
                                             bus::exact_standard_filter(bus::kIdOilFilm),
                                             bus::exact_standard_filter(bus::kIdTemperatures),
                                             bus::exact_standard_filter(bus::kIdOperatorCommand)};
  bus::SocketCanOptions ro;
  ro.interface = interface_;
  ro.filters = inputs;
  if (const bus::SocketCanError e = rx_.open(ro); e != bus::SocketCanError::kOk) {
    error = "CAN " + interface_ + ": " + bus::socketcan_error_name(e) + " (errno " +
            std::to_string(rx_.last_errno()) + ")";
    return false;
  }
  // The sending socket receives nothing: one filter for an extended id nobody sends.
  const std::array<bus::CanFilter, 1> none{bus::CanFilter{
      bus::kCanEffFlag | 0x1FFFFFFFU, bus::kCanEffFlag | bus::kCanRtrFlag | 0x1FFFFFFFU}};
  bus::SocketCanOptions to;
  to.interface = interface_;
  to.filters = none;
  to.error_mask = 0;
  if (const bus::SocketCanError e = tx_.open(to); e != bus::SocketCanError::kOk) {
    error = "CAN " + interface_ + " (send socket): " + bus::socketcan_error_name(e);
    return false;
  }
  outbox_ = std::make_unique<bus::CanOutbox>(tx_);
  return true;
}

void CanAdapter::start() {
  timespec rt{};
  clock_gettime(CLOCK_REALTIME, &rt);
  realtime_offset_ns_ =
      static_cast<std::int64_t>(rt.tv_sec) * 1000000000 + rt.tv_nsec - clock_.now_ns();
  stop_.store(false);
  thread_ = std::thread([this] { receive_loop(); });
}

void CanAdapter::stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

void CanAdapter::receive_loop() {
  bus::TimedFrame tf;
  std::string line;
  while (!stop_.load(std::memory_order_relaxed)) {
    if (!rx_.wait_readable(50)) continue;
    while (rx_.receive(tf) == bus::RxStatus::kOk) {
      const auto cs = static_cast<std::uint8_t>(rx_.controller_state());
      if (cs != state_.load(std::memory_order_relaxed)) {
        state_.store(cs, std::memory_order_relaxed);
        loop_.mailbox().publish_bus_state(cs);  // error-passive / bus-off: loop health
      }
      if (tf.frame.error()) continue;  // error frames: the controller state only
      received_.fetch_add(1, std::memory_order_relaxed);
      // The kernel's receive time (SO_TIMESTAMP: CLOCK_REALTIME) on the loop's clock
      // (CLOCK_MONOTONIC): taken when the frame arrived, not when this thread got to it.
      std::int64_t t = tf.time_ns - realtime_offset_ns_;
      const std::int64_t now = clock_.now_ns();
      if (tf.time_ns <= 0 || t > now || t < now - 1'000'000'000) t = now;  // no usable stamp
      const std::int64_t origin = record_ != nullptr ? record_->origin_ns() : 0;
      line.clear();
      bus::CanStatus st = bus::CanStatus::kWrongId;
      rt::CanInputResult r;
      rt::InputMailbox& mb = loop_.mailbox();
      switch (tf.frame.id()) {
        case bus::kIdEngineState: {
          bus::EngineStateMsg m;
          st = bus::decode_checked(tf.frame, m, monitors_[0]);
          if (bus::is_accepted(st)) {
            r = mapper_.engine_state(m, t, mb);
            rt::append_session_line(line, origin, mapper_.last_encoder());
            rt::append_session_line(line, origin, rt::SessionChannel::kSpeed, mapper_.last_speed());
          }
          break;
        }
        case bus::kIdPressures: {
          bus::PressuresMsg m;
          st = bus::decode_checked(tf.frame, m, monitors_[1]);
          if (bus::is_accepted(st)) {
            r = mapper_.pressures(m, t, mb);
            if (r.samples > 0) rt::append_session_line(line, origin, mapper_.last_pressure());
          }
          break;
        }
        case bus::kIdOilFilm: {
          bus::OilFilmMsg m;
          st = bus::decode_checked(tf.frame, m, monitors_[4]);
          if (bus::is_accepted(st)) {
            r = mapper_.oil_film(m, t, mb);
            rt::append_session_line(line, origin, rt::SessionChannel::kFilm, mapper_.last_film());
          }
          break;
        }
        case bus::kIdTemperatures: {
          bus::TemperaturesMsg m;
          st = bus::decode_checked(tf.frame, m, monitors_[2]);
          if (bus::is_accepted(st)) {
            r = mapper_.temperatures(m, t, mb);
            if (m.group == bus::TemperatureGroup::kFluids) {
              rt::append_session_line(line, origin, rt::SessionChannel::kOil, mapper_.last_oil());
              rt::append_session_line(line, origin, rt::SessionChannel::kCoolant,
                                      mapper_.last_coolant());
            } else if (r.samples > 0) {
              rt::append_session_line(line, origin, mapper_.last_ir());
            }
          }
          break;
        }
        case bus::kIdOperatorCommand: {
          bus::OperatorCommandMsg m;
          st = bus::decode_checked(tf.frame, m, monitors_[3]);
          if (bus::is_accepted(st)) {
            r = mapper_.command(m, t, mb);
            rt::append_session_line(line, origin, mapper_.last_command());
          }
          break;
        }
        default:
          break;
      }
      if (bus::is_accepted(st)) {
        accepted_.fetch_add(1, std::memory_order_relaxed);
        samples_.fetch_add(r.samples, std::memory_order_relaxed);
        if (record_ != nullptr && !line.empty()) record_->append_inputs(line);
      } else {
        rejected_.fetch_add(1, std::memory_order_relaxed);
      }
    }
  }
}

void CanAdapter::on_status(const rt::GuardStatus& s) {
  outbox_->post(rt::guard_state_message(s, last_reason_));
}

void CanAdapter::on_event(const rt::GuardEvent& e) {
  if (e.quantity < rt::kQuantityCount) last_reason_[e.quantity] = e.reason;
}

void CanAdapter::on_telemetry(const rt::Telemetry& t) {
  outbox_->post(rt::film_summary_message(t));
  outbox_->post(rt::sapphire_risk_message(t));
  outbox_->post(rt::sapphire_thermal_message(t));
  last_telemetry_ = t;
  have_telemetry_ = true;
}

void CanAdapter::on_health(const rt::HealthRecord& h) { health_ = h; }

void CanAdapter::tick(std::int64_t now_ns) {
  if (now_ns - last_slow_ns_ >= kSlowPeriodNs) {
    last_slow_ns_ = now_ns;
    outbox_->post(rt::heartbeat_message(loop_.state(), health_, controller_state()));
    if (have_telemetry_)
      outbox_->post(rt::wear_message(last_telemetry_, std::numeric_limits<double>::quiet_NaN()));
  }
  (void)outbox_->flush();
}

CanAdapterCounters CanAdapter::counters() const noexcept {
  return {received_.load(), accepted_.load(), rejected_.load(), samples_.load()};
}

}  // namespace ringguard::daemon
