#include "ringguard/rt/dds_map.hpp"

#include <algorithm>
#include <cmath>

namespace ringguard::rt {

namespace dds = bus::dds;

namespace {
dds::GuardLevel level_of(GuardLevel l) noexcept { return static_cast<dds::GuardLevel>(l); }
}  // namespace

void to_dds(const Telemetry& t, dds::RingFilm& out) noexcept {
  out = dds::RingFilm{};
  const std::size_t n = std::min<std::size_t>({t.nodes, dds::kRingNodes, kMaxRingNodes});
  out.node_count = static_cast<std::uint16_t>(n);
  out.sequence_number = t.step;
  out.time_ns = t.time_ns;
  out.crank_angle_deg = t.crank_deg;
  out.speed_rpm = t.speed_rpm;
  for (std::size_t i = 0; i < n; ++i) {
    out.h_min_m[i] = t.h_min_m[i];
    out.regime[i] = t.regime[i];
  }
  out.film_ratio_min = t.film_ratio_min;
  out.film_ratio_node =
      static_cast<std::uint16_t>(n == 0 ? 0 : std::min<std::size_t>(t.film_ratio_node, n - 1));
  out.estimate_status = static_cast<std::uint8_t>(t.estimate);
  out.guard_level = level_of(t.guard_level);
}

void to_dds(const Telemetry& t, dds::WearState& out) noexcept {
  out = dds::WearState{};
  out.wear_rate_node = t.wear_rate_node;
  out.sequence_number = t.step;
  out.time_ns = t.time_ns;
  out.wear_rate_max_m_per_s = t.wear_rate_max_m_per_s;
  out.bore_wear_max_m = t.bore_wear_max_m;
  out.asperity_share = t.asperity_share;
  out.friction_power_W = t.friction_power_W;
}

void to_dds(const Telemetry& t, dds::SapphireRisk& out) noexcept {
  out = dds::SapphireRisk{};
  out.thermal_status = static_cast<std::uint8_t>(t.thermal);
  out.sequence_number = t.step;
  out.time_ns = t.time_ns;
  out.risk_index = t.risk_index;
  out.criterion = static_cast<dds::RiskCriterion>(std::min<std::uint8_t>(t.risk_criterion, 4));
  out.risk_node = t.risk_node;
  out.surface_temperature_max_K = t.surface_temperature_max_K;
  out.through_wall_delta_K = t.through_wall_delta_K;
  out.stress_ratio = t.stress_ratio;
  out.heating_rate_K_per_s = t.heating_rate_K_per_s;
  out.ir_corrections = t.ir_corrections;
}

void to_dds(const HealthRecord& h, dds::LoopStatistics& out) noexcept {
  out = dds::LoopStatistics{};
  out.escalated = h.escalated;
  out.sequence_number = h.step;
  out.time_ns = h.time_ns;
  out.steps = h.loop.steps;
  out.overruns = h.loop.overruns;
  out.skipped_periods = h.loop.skipped_periods;
  out.escalations = h.loop.escalations;
  out.latency_p50_ns = h.latency_p50_ns;
  out.latency_p99_ns = h.latency_p99_ns;
  out.latency_max_ns = h.latency_max_ns;
  out.compute_p50_ns = h.compute_p50_ns;
  out.compute_p99_ns = h.compute_p99_ns;
  out.compute_max_ns = h.compute_max_ns;
  out.telemetry_dropped = h.telemetry_dropped;
  out.status_dropped = h.status_dropped;
  out.health_dropped = h.health_dropped;
  out.events_dropped = h.events_dropped;
  out.inputs_rejected = h.inputs_rejected;
  out.commands_missed = h.commands_missed;
}

dds::GuardReason to_dds(GuardReason r) noexcept { return static_cast<dds::GuardReason>(r); }

void to_dds(const GuardStatus& s, std::size_t q,
            const std::array<dds::GuardReason, kQuantityCount>& last_reason,
            dds::GuardStatus& out) noexcept {
  out = dds::GuardStatus{};
  if (q >= kQuantityCount) return;
  out.quantity = static_cast<dds::GuardQuantity>(q);
  out.latched = s.latched[q];
  out.sequence_number = s.step;
  out.time_ns = s.time_ns;
  out.crank_angle_deg = s.crank_deg;
  out.level = level_of(s.level[q]);
  out.overall_level = level_of(s.overall);
  out.reason = last_reason[q];
  if (q < kAnalogCount) {
    out.value = s.value[q];
  } else if (q < kAnalogCount + kChannelCount) {
    const ChannelStatus c = s.channel[q - kAnalogCount];
    out.channel_status = static_cast<std::uint8_t>(c);
    out.value = is_invalid(c) ? 1.0 : 0.0;
  } else {
    out.value = s.level[q] != GuardLevel::kOk ? 1.0 : 0.0;  // loop health escalated
  }
  out.last_command_sequence = s.last_command_sequence;
}

EngineStateSamples from_dds(const dds::EngineState& m, std::int64_t t_ns) noexcept {
  EngineStateSamples s;
  s.crank = {t_ns, m.crank_angle_deg};
  s.speed = {t_ns, m.speed_rpm};
  s.oil = {t_ns, m.oil_temperature_K};
  s.coolant = {t_ns, m.coolant_temperature_K};
  s.pressure.time_ns = t_ns;
  s.pressure.count = static_cast<std::uint32_t>(
      std::min<std::size_t>({m.pressure_count, dds::kPressurePairsMax, kMaxPressureSamples}));
  for (std::size_t k = 0; k < s.pressure.count; ++k) {
    s.pressure.crank_deg[k] = m.pressure_crank_deg[k];
    s.pressure.pressure_Pa[k] = m.cylinder_pressure_Pa[k];
  }
  return s;
}

int publish(const EngineStateSamples& s, InputMailbox& mb) noexcept {
  mb.publish_encoder(s.crank);
  mb.publish_speed(s.speed);
  mb.publish_oil_temperature(s.oil);
  mb.publish_coolant_temperature(s.coolant);
  if (s.pressure.count == 0) return 4;
  mb.publish_cylinder_pressure(s.pressure);
  return 5;
}

int publish_engine_state(const dds::EngineState& m, std::int64_t t_ns, InputMailbox& mb) noexcept {
  return publish(from_dds(m, t_ns), mb);
}

OperatorCommand from_dds(const dds::Command& m, std::int64_t t_ns) noexcept {
  OperatorCommand c;
  c.time_ns = t_ns;
  c.sequence = m.sequence_number;
  c.code = m.code == dds::CommandCode::kResetGuard ? CommandCode::kResetGuard : CommandCode::kNone;
  return c;
}

dds::CommandAck command_ack(const dds::Command& command, const GuardStatus& s) noexcept {
  dds::CommandAck a;
  a.sender_id = command.sender_id;
  a.sequence_number = command.sequence_number;
  a.time_ns = s.time_ns;
  a.code = command.code;
  if (command.code != dds::CommandCode::kResetGuard) {
    a.status = dds::AckStatus::kAccepted;
    a.reason = dds::AckReason::kNone;
    return a;
  }
  switch (s.last_reset) {
    case ResetStatus::kAccepted:
      a.status = dds::AckStatus::kAccepted;
      a.reason = dds::AckReason::kNone;
      break;
    case ResetStatus::kNothingLatched:
      a.status = dds::AckStatus::kAccepted;
      a.reason = dds::AckReason::kNothingLatched;
      break;
    case ResetStatus::kCausePersists:
      a.status = dds::AckStatus::kRefused;
      a.reason = dds::AckReason::kCausePersists;
      break;
  }
  return a;
}

}  // namespace ringguard::rt
