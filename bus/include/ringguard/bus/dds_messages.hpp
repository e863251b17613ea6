// The DDS topics' samples as plain C++ values (issue 8; bus/idl/ringguard.idl is the wire
// contract, bus/README-dds.md the tables). One struct per IDL type, field for field, same
// units and order; src/dds_cyclone.cpp static_asserts that the sizes, versions and
// enumerator values agree with the idlc output. This header needs no DDS: the in-process
// loopback (dds_loopback.hpp) and rt/ use it without Cyclone.
//
// Plain values: trivially copyable, compared field by field. engine_id and version are stamped by
// the bus on publish (BusConfig::engine_id, the
// *_VERSION below); callers fill the rest. validate() states each type's valid ranges; a
// publish of an invalid sample is refused (PublishStatus::kInvalid) and a received invalid
// sample is dropped and counted — NaN is a valid value wherever the guard may see one (it
// means "no valid estimate"), never in a count, index or enumeration.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace ringguard::bus::dds {

// Sizes (IDL RING_NODES, GUARD_QUANTITY_COUNT, PRESSURE_PAIRS_MAX).
inline constexpr std::size_t kRingNodes = 91;
inline constexpr std::size_t kGuardQuantityCount = 15;
inline constexpr std::size_t kPressurePairsMax = 32;

// Topic versions (IDL *_VERSION): bump on any change of the type.
inline constexpr std::uint16_t kRingFilmVersion = 1;
inline constexpr std::uint16_t kWearStateVersion = 1;
inline constexpr std::uint16_t kSapphireRiskVersion = 1;
inline constexpr std::uint16_t kGuardStatusVersion = 1;
inline constexpr std::uint16_t kHeartbeatVersion = 1;
inline constexpr std::uint16_t kLoopStatisticsVersion = 1;
inline constexpr std::uint16_t kEngineStateVersion = 1;
inline constexpr std::uint16_t kCommandVersion = 1;
inline constexpr std::uint16_t kCommandAckVersion = 1;

/// IDL GuardLevel (models::GuardLevel, same values).
enum class GuardLevel : std::uint8_t { kOk = 0, kWarn, kAlarm, kShutdown };

/// IDL GuardQuantity: the guard's quantities in its own order (rt/guard.hpp quantity_index).
enum class GuardQuantity : std::uint8_t {
  kFilmRatio = 0,
  kAsperityShare,
  kWearRate,
  kSurfaceTemperature,
  kThroughWallDelta,
  kStressRatio,
  kHeatingRate,
  kInputCrankAngle,
  kInputSpeed,
  kInputCylinderPressure,
  kInputOilTemperature,
  kInputCoolantTemperature,
  kInputIrZones,
  kInputSuppliedFilm,
  kLoopHealth,
};
/// "film_ratio", …, "input.crank_angle", …, "loop_health" (rt's quantity_name); "?" outside.
[[nodiscard]] const char* guard_quantity_name(GuardQuantity q) noexcept;

/// IDL GuardReason (rt::GuardReason, same values, plus kNone).
enum class GuardReason : std::uint8_t {
  kExceeded = 0,
  kCleared,
  kInvalidValue,
  kInputInvalid,
  kInputRestored,
  kLoopOverruns,
  kLoopRecovered,
  kReset,
  kResetRefused,
  kBusFault,  ///< loop health: the guard's CAN controller error-passive or bus-off
  kNone,      ///< no change since the run started
};

/// IDL RiskCriterion (models::RiskCriterion, same values).
enum class RiskCriterion : std::uint8_t {
  kSurfaceTemperature = 0,
  kThermalStress,
  kWallTemperatureDifference,
  kHeatingRate,
  kNone,
};

enum class CommandCode : std::uint8_t { kNone = 0, kResetGuard };
enum class AckStatus : std::uint8_t { kAccepted = 0, kRefused };
enum class AckReason : std::uint8_t {
  kNone = 0,            ///< accepted
  kCausePersists,       ///< reset refused: a latched quantity's SHUTDOWN cause persists
  kNothingLatched,      ///< reset with nothing latched (accepted or refused)
  kUnknownCode,         ///< the bus answered: code unknown to this guard
  kUnsupportedVersion,  ///< the bus answered: command version differs from kCommandVersion
  kNotReady,            ///< the loop is not active
  kOverwritten,         ///< a newer command replaced it before the loop saw it
};

// ---- guard outputs -------------------------------------------------------------------

struct RingFilm {
  std::uint32_t engine_id{0};                     ///< stamped by the bus
  std::uint16_t version{0};                       ///< stamped by the bus (kRingFilmVersion)
  std::uint16_t node_count{0};                    ///< nodes used, 1 … kRingNodes; the rest 0
  std::uint64_t sequence_number{0};               ///< loop step
  std::int64_t time_ns{0};                        ///< step wake-up time (loop clock, ns)
  double crank_angle_deg{0.0};                    ///< 0 ≤ θ < 720 (deg)
  double speed_rpm{0.0};                          ///< (rpm)
  std::array<double, kRingNodes> h_min_m{};       ///< minimum film per node (m)
  std::array<std::uint8_t, kRingNodes> regime{};  ///< models::Regime 1 … 5 (0: none)
  double film_ratio_min{0.0};                     ///< min h/σ (dimensionless)
  std::uint16_t film_ratio_node{0};               ///< its node, < node_count
  std::uint8_t estimate_status{0};                ///< rt::EstimateStatus
  GuardLevel guard_level{GuardLevel::kOk};        ///< overall level at that step

  bool operator==(const RingFilm&) const = default;  ///< field by field (NaN ≠ NaN)
};

struct WearState {
  std::uint32_t engine_id{0};
  std::uint16_t version{0};
  std::uint16_t wear_rate_node{0};  ///< node of wear_rate_max_m_per_s
  std::uint64_t sequence_number{0};
  std::int64_t time_ns{0};
  double wear_rate_max_m_per_s{0.0};  ///< highest bore wear depth rate (m/s)
  double bore_wear_max_m{0.0};        ///< highest accumulated bore wear (m)
  double asperity_share{0.0};         ///< asperity / total ring load (0 … 1)
  double friction_power_W{0.0};       ///< total over the ring (W)

  bool operator==(const WearState&) const = default;  ///< field by field (NaN ≠ NaN)
};

struct SapphireRisk {
  std::uint32_t engine_id{0};
  std::uint16_t version{0};
  std::uint8_t thermal_status{0};  ///< models::SapphireStatus
  std::uint64_t sequence_number{0};
  std::int64_t time_ns{0};
  double risk_index{0.0};  ///< max over criteria of value / allowed (1 = at the limit)
  RiskCriterion criterion{RiskCriterion::kNone};
  std::int32_t risk_node{-1};  ///< FE node (−1 none)
  double surface_temperature_max_K{0.0};
  double through_wall_delta_K{0.0};
  double stress_ratio{0.0};
  double heating_rate_K_per_s{0.0};
  std::uint64_t ir_corrections{0};

  bool operator==(const SapphireRisk&) const = default;  ///< field by field (NaN ≠ NaN)
};

struct LoopStatistics {
  std::uint32_t engine_id{0};
  std::uint16_t version{0};
  bool escalated{false};
  std::uint64_t sequence_number{0};
  std::int64_t time_ns{0};
  std::uint64_t steps{0};
  std::uint64_t overruns{0};
  std::uint64_t skipped_periods{0};
  std::uint64_t escalations{0};
  std::int64_t latency_p50_ns{0}, latency_p99_ns{0}, latency_max_ns{0};  ///< wake-up latency
  std::int64_t compute_p50_ns{0}, compute_p99_ns{0}, compute_max_ns{0};  ///< compute time
  std::uint64_t telemetry_dropped{0}, status_dropped{0}, health_dropped{0}, events_dropped{0};
  std::uint64_t inputs_rejected{0};
  std::uint64_t commands_missed{0};

  bool operator==(const LoopStatistics&) const = default;  ///< field by field (NaN ≠ NaN)
};

/// One instance per (engine_id, quantity).
struct GuardStatus {
  std::uint32_t engine_id{0};
  GuardQuantity quantity{GuardQuantity::kFilmRatio};  ///< key, < kGuardQuantityCount
  std::uint16_t version{0};
  bool latched{false};
  std::uint8_t channel_status{0};  ///< input quantities: rt::ChannelStatus; others 0
  std::uint64_t sequence_number{0};
  std::int64_t time_ns{0};
  double crank_angle_deg{0.0};
  GuardLevel level{GuardLevel::kOk};
  GuardLevel overall_level{GuardLevel::kOk};
  GuardReason reason{GuardReason::kNone};
  double value{0.0};  ///< the quantity's unit; 1/0 inputs and loop health; NaN invalid
  std::uint32_t last_command_sequence{0};

  bool operator==(const GuardStatus&) const = default;  ///< field by field (NaN ≠ NaN)
};

struct Heartbeat {
  std::uint32_t engine_id{0};
  std::uint16_t version{0};
  std::uint8_t loop_state{0};  ///< rt::LoopState
  GuardLevel overall_level{GuardLevel::kOk};
  std::uint64_t sequence_number{0};
  std::int64_t time_ns{0};

  bool operator==(const Heartbeat&) const = default;  ///< field by field (NaN ≠ NaN)
};

// ---- inputs --------------------------------------------------------------------------

struct EngineState {
  std::uint32_t engine_id{0};
  std::uint16_t version{0};
  std::uint16_t pressure_count{0};  ///< pairs used, 0 … kPressurePairsMax
  std::uint64_t sequence_number{0};
  std::int64_t time_ns{0};  ///< when measured (sender's clock, ns)
  double crank_angle_deg{0.0};
  double speed_rpm{0.0};
  double oil_temperature_K{0.0};
  double coolant_temperature_K{0.0};
  std::array<double, kPressurePairsMax> pressure_crank_deg{};
  std::array<double, kPressurePairsMax> cylinder_pressure_Pa{};  ///< absolute (Pa)

  bool operator==(const EngineState&) const = default;  ///< field by field (NaN ≠ NaN)
};

struct Command {
  std::uint32_t engine_id{0};  ///< the guard it is for (stamped: BusConfig::engine_id)
  std::uint16_t version{0};
  std::uint32_t sender_id{0};        ///< the operator console, ≥ 1
  std::uint32_t sequence_number{0};  ///< per sender, ≥ 1
  std::int64_t time_ns{0};
  CommandCode code{CommandCode::kNone};

  bool operator==(const Command&) const = default;  ///< field by field (NaN ≠ NaN)
};

struct CommandAck {
  std::uint32_t engine_id{0};  ///< the guard answering (stamped)
  std::uint16_t version{0};
  std::uint32_t sender_id{0};        ///< of the command
  std::uint32_t sequence_number{0};  ///< of the command
  std::int64_t time_ns{0};
  CommandCode code{CommandCode::kNone};
  AckStatus status{AckStatus::kRefused};
  AckReason reason{AckReason::kNone};

  bool operator==(const CommandAck&) const = default;  ///< field by field (NaN ≠ NaN)
};

// ---- topics --------------------------------------------------------------------------

enum class Topic : std::uint8_t {
  kRingFilm = 0,
  kWearState,
  kSapphireRisk,
  kLoopStatistics,
  kGuardStatus,
  kHeartbeat,
  kEngineState,
  kCommand,
  kCommandAck,
};
inline constexpr std::size_t kTopicCount = 9;

/// The four traffic classes (bus/README-dds.md QoS table).
enum class TrafficClass : std::uint8_t {
  kTelemetry = 0,  ///< best effort, keep last 1, deadline: RingFilm … LoopStatistics, EngineState
  kStatus,         ///< reliable, keep last 1 per key, transient local: GuardStatus
  kHeartbeat,      ///< reliable, keep last 1, liveliness manual by topic
  kCommand,        ///< reliable, keep last BusConfig::command_history: Command, CommandAck
};

/// The DDS topic name, e.g. "ringguard_ring_film"; "?" outside.
[[nodiscard]] const char* topic_name(Topic t) noexcept;
[[nodiscard]] TrafficClass traffic_class(Topic t) noexcept;

/// The message type ↔ topic map.
template <class M>
struct TopicOf;
#define RINGGUARD_DDS_TOPIC_OF(Type, topic_value, version_value) \
  template <>                                                    \
  struct TopicOf<Type> {                                         \
    static constexpr Topic kTopic = topic_value;                 \
    static constexpr std::uint16_t kVersion = version_value;     \
  }
RINGGUARD_DDS_TOPIC_OF(RingFilm, Topic::kRingFilm, kRingFilmVersion);
RINGGUARD_DDS_TOPIC_OF(WearState, Topic::kWearState, kWearStateVersion);
RINGGUARD_DDS_TOPIC_OF(SapphireRisk, Topic::kSapphireRisk, kSapphireRiskVersion);
RINGGUARD_DDS_TOPIC_OF(LoopStatistics, Topic::kLoopStatistics, kLoopStatisticsVersion);
RINGGUARD_DDS_TOPIC_OF(GuardStatus, Topic::kGuardStatus, kGuardStatusVersion);
RINGGUARD_DDS_TOPIC_OF(Heartbeat, Topic::kHeartbeat, kHeartbeatVersion);
RINGGUARD_DDS_TOPIC_OF(EngineState, Topic::kEngineState, kEngineStateVersion);
RINGGUARD_DDS_TOPIC_OF(Command, Topic::kCommand, kCommandVersion);
RINGGUARD_DDS_TOPIC_OF(CommandAck, Topic::kCommandAck, kCommandAckVersion);
#undef RINGGUARD_DDS_TOPIC_OF

// ---- valid ranges (bus/README-dds.md "Valid ranges") ---------------------------------
// Structural checks only — counts, indices, enumerations, the version; physical values
// are the guard's business (a NaN film is a valid sample that says "no estimate").
// `check_version` false: the version is not looked at (publish, before stamping).
[[nodiscard]] bool validate(const RingFilm& m, bool check_version = true) noexcept;
[[nodiscard]] bool validate(const WearState& m, bool check_version = true) noexcept;
[[nodiscard]] bool validate(const SapphireRisk& m, bool check_version = true) noexcept;
[[nodiscard]] bool validate(const LoopStatistics& m, bool check_version = true) noexcept;
[[nodiscard]] bool validate(const GuardStatus& m, bool check_version = true) noexcept;
[[nodiscard]] bool validate(const Heartbeat& m, bool check_version = true) noexcept;
[[nodiscard]] bool validate(const EngineState& m, bool check_version = true) noexcept;
[[nodiscard]] bool validate(const Command& m, bool check_version = true) noexcept;
[[nodiscard]] bool validate(const CommandAck& m, bool check_version = true) noexcept;

}  // namespace ringguard::bus::dds
