#include "dds_adapter.hpp"

#include <time.h>

#include <exception>

#include "ringguard/rt/session_log.hpp"

namespace ringguard::daemon {

namespace dds = bus::dds;

namespace {
constexpr std::int64_t kHeartbeatPeriodNs = 100'000'000;

}  // namespace

DdsAdapter::DdsAdapter(rt::Loop& loop, SessionRecord* record, bool inputs)
    : loop_(loop), record_(record), take_inputs_(inputs) {
  last_reason_.fill(dds::GuardReason::kNone);
}

DdsAdapter::~DdsAdapter() { close(); }

bool DdsAdapter::open(std::uint32_t domain_id, std::uint32_t engine_id, const std::string& xml,
                      const std::string& partition, std::string& error) {
  try {
    dds::CycloneConfig c;
    c.domain_id = domain_id;
    c.xml = xml;
    c.partition = partition;
    bus_ = std::make_unique<dds::CycloneBus>(c, dds::guard_bus_config(engine_id), *this);
    return true;
  } catch (const std::exception& e) {
    error = std::string("DDS domain ") + std::to_string(domain_id) + ": " + e.what();
    return false;
  }
}

void DdsAdapter::close() {
  if (bus_) {
    (void)bus_->flush(500'000'000);  // what is queued goes out before the participant goes
    bus_.reset();
  }
}

void DdsAdapter::on_event(const rt::GuardEvent& e) {
  if (e.quantity < rt::kQuantityCount) last_reason_[e.quantity] = rt::to_dds(e.reason);
}

void DdsAdapter::on_status(const rt::GuardStatus& s) {
  overall_ = s.overall;
  dds::GuardStatus g;
  for (std::size_t q = 0; q < rt::kQuantityCount; ++q) {
    rt::to_dds(s, q, last_reason_, g);
    (void)bus_->publish(g);
  }
  std::lock_guard<std::mutex> lock(pending_mutex_);
  if (pending_ && s.last_command_sequence == pending_command_.sequence_number) {
    (void)bus_->publish(rt::command_ack(pending_command_, s));
    pending_ = false;
    ++acks_;
  }
}

void DdsAdapter::on_telemetry(const rt::Telemetry& t) {
  dds::RingFilm f;
  rt::to_dds(t, f);
  (void)bus_->publish(f);
  dds::WearState w;
  rt::to_dds(t, w);
  (void)bus_->publish(w);
  dds::SapphireRisk r;
  rt::to_dds(t, r);
  (void)bus_->publish(r);
}

void DdsAdapter::on_health(const rt::HealthRecord& h) {
  dds::LoopStatistics l;
  rt::to_dds(h, l);
  (void)bus_->publish(l);
}

void DdsAdapter::tick(std::int64_t now_ns) {
  if (now_ns - last_heartbeat_ns_ < kHeartbeatPeriodNs) return;
  last_heartbeat_ns_ = now_ns;
  dds::Heartbeat hb;
  hb.loop_state = static_cast<std::uint8_t>(loop_.state());
  hb.overall_level = static_cast<dds::GuardLevel>(overall_);
  hb.sequence_number = ++heartbeats_;
  hb.time_ns = now_ns;
  (void)bus_->publish(hb);
}

void DdsAdapter::on_engine_state(const dds::EngineState& m) noexcept {
  if (!take_inputs_) return;
  const rt::EngineStateSamples s = rt::from_dds(m, clock_.now_ns());
  (void)rt::publish(s, loop_.mailbox());
  inputs_.fetch_add(1, std::memory_order_relaxed);
  if (record_ == nullptr) return;
  try {
    std::string line;
    const std::int64_t o = record_->origin_ns();
    rt::append_session_line(line, o, s.crank);
    rt::append_session_line(line, o, rt::SessionChannel::kSpeed, s.speed);
    rt::append_session_line(line, o, rt::SessionChannel::kOil, s.oil);
    rt::append_session_line(line, o, rt::SessionChannel::kCoolant, s.coolant);
    if (s.pressure.count > 0) rt::append_session_line(line, o, s.pressure);
    record_->append_inputs(line);
  } catch (...) {  // an allocation failure costs the record line, never the sample
  }
}

void DdsAdapter::on_command(const dds::Command& m) noexcept {
  if (!take_inputs_) return;
  const std::int64_t t = clock_.now_ns();
  {
    std::lock_guard<std::mutex> lock(pending_mutex_);
    if (pending_) {  // replaced before the loop saw it: answered now, never left hanging
      dds::CommandAck a;
      a.sender_id = pending_command_.sender_id;
      a.sequence_number = pending_command_.sequence_number;
      a.time_ns = t;
      a.code = pending_command_.code;
      a.status = dds::AckStatus::kRefused;
      a.reason = dds::AckReason::kOverwritten;
      (void)bus_->publish(a);
    }
    pending_ = true;
    pending_command_ = m;
  }
  loop_.mailbox().publish_command(rt::from_dds(m, t));
  inputs_.fetch_add(1, std::memory_order_relaxed);
  if (record_ == nullptr) return;
  try {
    std::string line;
    rt::append_session_line(line, record_->origin_ns(), rt::from_dds(m, t));
    record_->append_inputs(line);
  } catch (...) {
  }
}

}  // namespace ringguard::daemon
