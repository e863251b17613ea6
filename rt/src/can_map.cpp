#include "ringguard/rt/can_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ringguard::rt {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bus::CanLevel can_level(GuardLevel l) noexcept { return static_cast<bus::CanLevel>(l); }

bool held(const Telemetry& t) noexcept {
  return t.estimate == EstimateStatus::kHeld || t.estimate == EstimateStatus::kEstimatorError;
}
}  // namespace

bus::GuardStateMsg guard_state_message(
    const GuardStatus& s, const std::array<GuardReason, kQuantityCount>& last_reason) noexcept {
  static_assert(kQuantityCount == bus::kCanQuantityCount, "the DBC carries every quantity");
  bus::GuardStateMsg m;
  m.overall = can_level(s.overall);
  m.changed = s.changed;
  std::size_t worst = kQuantityCount;
  for (std::size_t q = 0; q < kQuantityCount; ++q) {
    m.level[q] = can_level(s.level[q]);
    m.latched = m.latched || s.latched[q];
    if (s.level[q] != GuardLevel::kOk && (worst == kQuantityCount || s.level[q] > s.level[worst])) {
      worst = q;
    }
  }
  if (worst < kQuantityCount) {
    m.worst_quantity = static_cast<std::uint8_t>(worst);
    m.worst_reason = static_cast<std::uint8_t>(last_reason[worst]);
  }
  m.last_reset = s.last_command_sequence == 0 ? bus::CanResetStatus::kNone
                                              : static_cast<bus::CanResetStatus>(s.last_reset);
  m.command_sequence_lsb = static_cast<std::uint8_t>(s.last_command_sequence & 0xFFU);
  return m;
}

bus::FilmSummaryMsg film_summary_message(const Telemetry& t) noexcept {
  bus::FilmSummaryMsg m;
  if (held(t) || t.nodes == 0) return m;  // every signal invalid
  const std::size_t n = std::min<std::size_t>(t.nodes, kMaxRingNodes);
  double h_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) h_min = std::min(h_min, t.h_min_m[i]);
  m.film_min_m = std::isfinite(h_min) ? h_min : kNaN;
  m.film_ratio_min = t.film_ratio_min;
  if (t.film_ratio_node < n) {
    m.film_ratio_node = static_cast<std::uint8_t>(std::min<std::size_t>(t.film_ratio_node, 126));
    m.regime = t.regime[t.film_ratio_node];
  }
  m.asperity_share = t.asperity_share;
  m.friction_power_W = t.friction_power_W;
  return m;
}

bus::SapphireRiskMsg sapphire_risk_message(const Telemetry& t) noexcept {
  bus::SapphireRiskMsg m;
  m.risk_index = t.risk_index;
  m.criterion = t.risk_criterion;
  m.risk_node = t.risk_node;
  m.heating_rate_K_per_s = t.heating_rate_K_per_s;
  return m;
}

bus::SapphireThermalMsg sapphire_thermal_message(const Telemetry& t) noexcept {
  bus::SapphireThermalMsg m;
  m.thermal_status = static_cast<std::uint8_t>(t.thermal);
  m.surface_temperature_max_K = t.surface_temperature_max_K;
  m.through_wall_delta_K = t.through_wall_delta_K;
  m.stress_ratio = t.stress_ratio;
  return m;
}

bus::WearMsg wear_message(const Telemetry& t, double ring_wear_max_m) noexcept {
  bus::WearMsg m;
  if (!held(t)) m.bore_wear_rate_max_m_per_s = t.wear_rate_max_m_per_s;
  m.bore_wear_max_m = t.bore_wear_max_m;
  m.ring_wear_m = ring_wear_max_m;
  return m;
}

bus::HeartbeatMsg heartbeat_message(LoopState state, const HealthRecord& h,
                                    bus::ControllerState can_state) noexcept {
  bus::HeartbeatMsg m;
  m.loop_state = static_cast<bus::CanLoopState>(state);
  m.escalated = h.escalated;
  m.overruns = h.loop.overruns;
  m.latency_p99_s = static_cast<double>(h.latency_p99_ns) * 1e-9;
  m.compute_p99_s = static_cast<double>(h.compute_p99_ns) * 1e-9;
  m.can_state = can_state;
  return m;
}

CanInputMapper::CanInputMapper(std::size_t ir_zones) noexcept
    : ir_zones_(std::min(ir_zones, kMaxIrZones)) {}

CanInputResult CanInputMapper::engine_state(const bus::EngineStateMsg& m, std::int64_t t_ns,
                                            InputMailbox& mb) noexcept {
  encoder_ = {t_ns, m.crank_deg};
  speed_ = {t_ns, m.speed_rpm};
  mb.publish_encoder(encoder_);
  mb.publish_speed(speed_);
  if (std::isfinite(m.crank_deg)) {
    have_angle_ = true;
    angle_deg_ = m.crank_deg;
  }
  return {2};
}

CanInputResult CanInputMapper::pressures(const bus::PressuresMsg& m, std::int64_t t_ns,
                                         InputMailbox& mb) noexcept {
  if (!have_angle_) return {0};
  pressure_ = PressureBlock{};
  pressure_.time_ns = t_ns;
  pressure_.count = 1;
  pressure_.crank_deg[0] = angle_deg_;
  pressure_.pressure_Pa[0] = m.cylinder_pressure_Pa;
  mb.publish_cylinder_pressure(pressure_);
  return {1};
}

CanInputResult CanInputMapper::oil_film(const bus::OilFilmMsg& m, std::int64_t t_ns,
                                        InputMailbox& mb) noexcept {
  film_ = {t_ns, m.supplied_film_m};
  mb.publish_supplied_film(film_);
  return {1};
}

CanInputResult CanInputMapper::temperatures(const bus::TemperaturesMsg& m, std::int64_t t_ns,
                                            InputMailbox& mb) noexcept {
  switch (m.group) {
    case bus::TemperatureGroup::kFluids:
      oil_ = {t_ns, m.oil_K};
      coolant_ = {t_ns, m.coolant_K};
      mb.publish_oil_temperature(oil_);
      mb.publish_coolant_temperature(coolant_);
      return {2};
    case bus::TemperatureGroup::kIrZones: {
      if (ir_zones_ == 0) return {0};
      const std::size_t first = m.first_index;
      if (first != next_zone_) {  // a gap or a restart: start over at this frame if it is 0
        if (next_zone_ != 0) ++ir_restarts_;
        next_zone_ = 0;
        if (first != 0) return {0};
      }
      for (std::size_t k = 0; k < bus::kTemperaturesPerFrame && next_zone_ < ir_zones_; ++k) {
        assembling_.zone_K[next_zone_++] = m.zone_K[k];
      }
      if (next_zone_ < ir_zones_) return {0};
      assembling_.count = static_cast<std::uint32_t>(ir_zones_);
      assembling_.time_ns = t_ns;
      ir_ = assembling_;
      mb.publish_ir(ir_);
      ++ir_frames_;
      next_zone_ = 0;
      return {1};
    }
    case bus::TemperatureGroup::kBore:
      return {0};
  }
  return {0};
}

CanInputResult CanInputMapper::command(const bus::OperatorCommandMsg& m, std::int64_t t_ns,
                                       InputMailbox& mb) noexcept {
  command_.time_ns = t_ns;
  command_.sequence = m.sequence;
  command_.code =
      m.command == bus::OperatorCommandCode::kReset ? CommandCode::kResetGuard : CommandCode::kNone;
  mb.publish_command(command_);
  return {1};
}

}  // namespace ringguard::rt
