// Names and valid ranges of the DDS samples (dds_messages.hpp).
#include "ringguard/bus/dds_messages.hpp"

#include <cmath>

namespace ringguard::bus::dds {

namespace {

constexpr bool level_ok(GuardLevel l) noexcept { return l <= GuardLevel::kShutdown; }
constexpr bool version_ok(std::uint16_t got, std::uint16_t want, bool check) noexcept {
  return !check || got == want;
}
bool angle_ok(double deg) noexcept { return std::isnan(deg) || (deg >= 0.0 && deg < 720.0); }

}  // namespace

const char* guard_quantity_name(GuardQuantity q) noexcept {
  switch (q) {
    case GuardQuantity::kFilmRatio:
      return "film_ratio";
    case GuardQuantity::kAsperityShare:
      return "asperity_share";
    case GuardQuantity::kWearRate:
      return "wear_rate";
    case GuardQuantity::kSurfaceTemperature:
      return "surface_temperature";
    case GuardQuantity::kThroughWallDelta:
      return "through_wall_delta";
    case GuardQuantity::kStressRatio:
      return "stress_ratio";
    case GuardQuantity::kHeatingRate:
      return "heating_rate";
    case GuardQuantity::kInputCrankAngle:
      return "input.crank_angle";
    case GuardQuantity::kInputSpeed:
      return "input.speed";
    case GuardQuantity::kInputCylinderPressure:
      return "input.cylinder_pressure";
    case GuardQuantity::kInputOilTemperature:
      return "input.oil_temperature";
    case GuardQuantity::kInputCoolantTemperature:
      return "input.coolant_temperature";
    case GuardQuantity::kInputIrZones:
      return "input.ir_zones";
    case GuardQuantity::kInputSuppliedFilm:
      return "input.supplied_film";
    case GuardQuantity::kLoopHealth:
      return "loop_health";
  }
  return "?";
}

const char* topic_name(Topic t) noexcept {
  switch (t) {
    case Topic::kRingFilm:
      return "ringguard_ring_film";
    case Topic::kWearState:
      return "ringguard_wear_state";
    case Topic::kSapphireRisk:
      return "ringguard_sapphire_risk";
    case Topic::kLoopStatistics:
      return "ringguard_loop_statistics";
    case Topic::kGuardStatus:
      return "ringguard_guard_status";
    case Topic::kHeartbeat:
      return "ringguard_heartbeat";
    case Topic::kEngineState:
      return "ringguard_engine_state";
    case Topic::kCommand:
      return "ringguard_command";
    case Topic::kCommandAck:
      return "ringguard_command_ack";
  }
  return "?";
}

TrafficClass traffic_class(Topic t) noexcept {
  switch (t) {
    case Topic::kGuardStatus:
      return TrafficClass::kStatus;
    case Topic::kHeartbeat:
      return TrafficClass::kHeartbeat;
    case Topic::kCommand:
    case Topic::kCommandAck:
      return TrafficClass::kCommand;
    case Topic::kRingFilm:
    case Topic::kWearState:
    case Topic::kSapphireRisk:
    case Topic::kLoopStatistics:
    case Topic::kEngineState:
      break;
  }
  return TrafficClass::kTelemetry;
}

bool validate(const RingFilm& m, bool check_version) noexcept {
  if (!version_ok(m.version, kRingFilmVersion, check_version)) return false;
  if (m.node_count < 1 || m.node_count > kRingNodes) return false;
  if (m.film_ratio_node >= m.node_count) return false;
  if (!level_ok(m.guard_level) || !angle_ok(m.crank_angle_deg)) return false;
  for (std::size_t i = 0; i < kRingNodes; ++i) {
    const bool used = i < m.node_count;
    // 0 on a used node: not computed yet (a held estimate); unused nodes carry 0.
    if (used ? m.regime[i] > 5 : m.regime[i] != 0) return false;
  }
  return true;
}

bool validate(const WearState& m, bool check_version) noexcept {
  return version_ok(m.version, kWearStateVersion, check_version) && m.wear_rate_node < kRingNodes;
}

bool validate(const SapphireRisk& m, bool check_version) noexcept {
  return version_ok(m.version, kSapphireRiskVersion, check_version) &&
         m.criterion <= RiskCriterion::kNone && m.risk_node >= -1;
}

bool validate(const LoopStatistics& m, bool check_version) noexcept {
  return version_ok(m.version, kLoopStatisticsVersion, check_version);
}

bool validate(const GuardStatus& m, bool check_version) noexcept {
  return version_ok(m.version, kGuardStatusVersion, check_version) &&
         static_cast<std::size_t>(m.quantity) < kGuardQuantityCount && level_ok(m.level) &&
         level_ok(m.overall_level) && m.level <= m.overall_level &&
         m.reason <= GuardReason::kNone && angle_ok(m.crank_angle_deg);
}

bool validate(const Heartbeat& m, bool check_version) noexcept {
  return version_ok(m.version, kHeartbeatVersion, check_version) && level_ok(m.overall_level);
}

bool validate(const EngineState& m, bool check_version) noexcept {
  return version_ok(m.version, kEngineStateVersion, check_version) &&
         m.pressure_count <= kPressurePairsMax;
}

bool validate(const Command& m, bool check_version) noexcept {
  return version_ok(m.version, kCommandVersion, check_version) && m.sender_id >= 1 &&
         m.sequence_number >= 1 && m.code == CommandCode::kResetGuard;
}

bool validate(const CommandAck& m, bool check_version) noexcept {
  if (!version_ok(m.version, kCommandAckVersion, check_version)) return false;
  if (m.sender_id < 1 || m.sequence_number < 1 || m.code > CommandCode::kResetGuard) return false;
  if (m.status > AckStatus::kRefused || m.reason > AckReason::kOverwritten) return false;
  // Refused needs a reason; accepted has none or "nothing latched" (the guard's choice).
  if (m.status == AckStatus::kRefused) return m.reason != AckReason::kNone;
  return m.reason == AckReason::kNone || m.reason == AckReason::kNothingLatched;
}

}  // namespace ringguard::bus::dds
